string source  # writing component
uint64 seq  # per writer, from 1
int64 stamp_ns  # wall clock when written (diagnostics only)

string name  # @key
Header header
string state  # starting, running, finished, failed
uint64 processed
uint64 errors
string last_error

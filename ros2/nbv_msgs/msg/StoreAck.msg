# store_writer: the sample of this key is durable in the store; or, with `finalized`, the store
# is finalised with every snippet of the dataset of source `scene_id` (then snippet_id is -1).
string scene_id  # @key
int32 snippet_id  # @key
Header header
bool stored  # false: the snippet had no valid labels, nothing to store
string store
bool finalized  # the store's report to a dataset source, not a snippet's

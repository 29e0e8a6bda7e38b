# store_writer: the sample of this key is durable in the store.
string scene_id  # @key
int32 snippet_id  # @key
Header header
bool stored  # false: the snippet had no valid labels, nothing to store
string store

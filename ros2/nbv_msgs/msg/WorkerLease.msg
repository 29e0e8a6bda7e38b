# mesh_oracle: this worker's lease on its share of the snippets, renewed several times per lease.
string worker  # @key unique per process: node name @ host : pid # nonce
Header header
string pool  # workers share snippets only within one pool
uint32 lease_ms
uint64 labeled  # snippets this worker labeled so far

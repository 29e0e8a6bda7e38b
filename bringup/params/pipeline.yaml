# Parameters of the labeling pipeline (ROS 2 style: a section per component, '/**' for all).
# Every component prints its full parameter list with --print-params; defaults live in the code.
store_writer:
  ros__parameters:
    store.samples_per_shard: 16
sensor_replay:
  ros__parameters:
    max_in_flight: 8
mesh_oracle:
  ros__parameters:
    shard: "0/1"
    num_threads: 2

# Parameters of the labeling pipeline (ROS 2 style: a section per component, '/**' for all). It
# holds only what differs from the defaults, which live in the code: every component prints its
# full parameter list with --print-params. Today the pipeline runs on the defaults, so that the
# store equals `nbv_label --store` with no options. A setting looks like:
#
# /**:
#   ros__parameters:
#     candidates.num_candidates: 60    # labeler settings belong in '/**': every worker needs them
# mesh_oracle:
#   ros__parameters:
#     num_threads: 2

# One step of a closed-loop episode (view_executor, docs/closed_loop.md): the view taken and the
# reconstruction's metrics after it; step 0 is the start. Published in step order.
string scene_id  # @key
int32 start_snippet  # @key
int32 step  # @key
Header header
string policy
int32 candidates  # kept candidates offered (0 at step 0)
int32 chosen_index  # into the kept candidates, -1 at step 0
int32 chosen_shell_index
float64[7] t_world_cam  # the view taken (identity at step 0)
float64[7] t_world_rig  # the rig after the step
float64 rri  # exact RRI of the step against the evaluation region
int64 added_points
int64 reconstruction_points
int64 points_in_region
float64 accuracy
float64 completeness
float64 chamfer
float64 precision
float64 recall
float64 fscore
float64 path_length_m
bool last  # the episode's final step
string ended_early  # why it stopped before K steps, "" otherwise

# Sampled and pruned candidates of a snippet (paper VI-B).
string scene_id  # @key
int32 snippet_id  # @key
Header header
float64[7] t_world_reference  # last rig pose after RotateYawCw90 (LUF)
float64[7] t_world_sampling  # gravity-aligned
float64[] shell_t_world_cam  # 7 per draw, RDF camera frame
byte[] shell_rejection  # per draw: 0 kept, 1 outside occupancy, 2 too close, 3 path, 4 over cap; point pruning: 5 unobserved, 6 floor/ceiling, 7 near points, 8 facing a surface
int32[] kept  # shell indices of the kept candidates
string config_sha256  # of the labeler configuration
string mesh_sha256  # of the mesh the shell was pruned against

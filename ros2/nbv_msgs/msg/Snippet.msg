# A 2 s snippet with its semi-dense point set P_t (paper IV-B).
string scene_id  # @key
int32 snippet_id  # @key
Header header
int64[] timestamps_us
float64[] t_world_rig  # 7 per frame
float64[3] gravity_world
float64[7] t_rig_rgb  # the RGB camera in the rig frame (VIN voxel anchor)
uint64[] point_uids
float32[] points_world  # x, y, z per point
float32[] inv_dist_std
float32[] dist_std
int32[] num_observations
byte point_source  # 0 observations, 1 frustum
bool has_bounds
float64[6] occupancy_bounds  # min xyz, max xyz
# Closed loop (view_executor): the reconstruction after step episode_step >= 1 of the episode
# from snippet episode_start, keyed by snippet_id = episode_step * 1000000 + episode_start.
# 0 and 0 for a snippet of a recording.
int32 episode_step
int32 episode_start
PointFilterReport point_filter  # of the snippet's scene
string mesh_sha256  # of the scene's GT mesh as the source read it; "" without

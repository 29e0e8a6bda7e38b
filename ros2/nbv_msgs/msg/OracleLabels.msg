# Oracle RRI labels of a snippet's kept candidates (paper VI-E).
string scene_id  # @key
int32 snippet_id  # @key
Header header
string mesh_sha256  # geometry::ContentSha256 of the mesh the labels are for
bool valid
string reason
int32 num_semidense_points
int32 crop_faces
float64[6] scoring_box
float64 accuracy_before
float64 completeness_before
int64 points_before
CameraModel camera
bool[] candidate_valid
string[] candidate_reason
float64[] rri
float64[] accuracy_after
float64[] completeness_after
int32[] num_points
float64[] hit_ratio
float64[5] timings_ms  # candidates, render, point->mesh, mesh->points, total

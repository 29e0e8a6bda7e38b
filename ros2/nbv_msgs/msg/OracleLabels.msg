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
# Entity labels (docs/entities.md), with entities.* on: per labeled entity (E, uid order) and per
# candidate and entity (C x E, row-major); entity_box and the pose as on nbv/scene_calibration.
bool entities_labeled
int64[] entity_uid
string[] entity_class
float64[] entity_t_world_object  # 7 per entity
float64[] entity_box  # 6 per entity
string[] entity_status  # ok, empty_crop, no_region_points
float64[] entity_distance_m
int32[] entity_crop_faces
float64[] entity_accuracy_before
float64[] entity_completeness_before
int64[] entity_points_before
string[] entity_candidate_status  # C x E: ok, misses_region, candidate_invalid ("" where the entity is not ok)
float64[] entity_rri  # C x E: RRI_e
float64[] entity_accuracy_after  # C x E
float64[] entity_completeness_after  # C x E
int32[] entity_num_points  # C x E: points of P_q in the region
float64[] rri_total  # C: eq. 51

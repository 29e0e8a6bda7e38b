# One scene's RGB calibration, which candidate cameras are derived from. Latched per scene and
# published for every scene, with a GT mesh or without (a real recording has none).
string scene_id  # @key
Header header
Calibration rgb
string mesh_sha256  # of the scene's GT mesh on nbv/scene_mesh; "" when it has none
# The scene's static objects as oriented boxes (docs/entities.md), in uid order; none when the
# scene has no object files.
int64[] entity_uid
string[] entity_class
float64[] entity_t_world_object  # 7 per entity (qw qx qy qz tx ty tz)
float64[] entity_box  # 6 per entity: min x y z, max x y z in the object frame

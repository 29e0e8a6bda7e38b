# The entity a person wants captured well in a scene (docs/entities.md), with eq. 51's weights;
# latched per scene. A new sample replaces the scene's focus; disposing the instance clears it.
# The entity in SceneCalibration's fields, exactly one.
string scene_id  # @key
Header header
int64[] entity_uid
string[] entity_class
float64[] entity_t_world_object  # 7 (qw qx qy qz tx ty tz)
float64[] entity_box  # 6: min x y z, max x y z in the object frame
float64 entity_weight  # w_e of eq. 51, > 0
float64 scene_weight  # lambda_scene of eq. 51, >= 0

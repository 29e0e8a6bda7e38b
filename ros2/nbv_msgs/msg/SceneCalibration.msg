# One scene's RGB calibration, which candidate cameras are derived from. Latched per scene and
# published for every scene, with a GT mesh or without (a real recording has none).
string scene_id  # @key
Header header
Calibration rgb
string mesh_sha256  # of the scene's GT mesh on nbv/scene_mesh; "" when it has none

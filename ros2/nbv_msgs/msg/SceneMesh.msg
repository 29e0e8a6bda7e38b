# One scene's GT mesh and the RGB calibration candidates are derived from. Latched per scene.
string scene_id  # @key
Header header
float32[] vertices  # x, y, z per vertex, m, world frame
uint32[] faces  # three vertex indices per face
Calibration rgb
string mesh_sha256  # geometry::ContentSha256 of the mesh: tells apart scenes of one id

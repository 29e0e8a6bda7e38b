# One scene's GT mesh, published only when the scene has one. Latched per scene.
string scene_id  # @key
Header header
float32[] vertices  # x, y, z per vertex, m, world frame
uint32[] faces  # three vertex indices per face
string mesh_sha256  # geometry::ContentSha256 of the mesh: tells apart scenes of one id

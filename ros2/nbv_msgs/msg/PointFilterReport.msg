# What the semi-dense point filters (snippets.filter.*) removed from a whole scene; all zero when
# they are off (the default).
int64 input
int64 removed_inv_dist_std
int64 removed_dist_std
int64 removed_statistical
int64 removed_radius
int64 removed_voxel

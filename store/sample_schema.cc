// SPDX-License-Identifier: Apache-2.0
#include "store/sample_schema.h"

#include <algorithm>

namespace nbv::store {

const std::vector<FieldSpec>& SampleFields() {
  static const std::vector<FieldSpec> kFields = {
      {"points_world", "<f4", {"N", "3"}, "snippet", "P_t, world frame, m"},
      {"points_uid", "<u8", {"N"}, "snippet", "semi-dense point uid (the points file's)"},
      {"points_inv_dist_std", "<f4", {"N"}, "snippet", "per point, 1/m"},
      {"points_dist_std", "<f4", {"N"}, "snippet", "per point, m"},
      {"points_num_obs", "<i4", {"N"}, "snippet", "observations of the point in the snippet"},
      {"frames_timestamp_us", "<i8", {"F"}, "snippet", "frame times"},
      {"frames_T_world_rig",
       "<f8",
       {"F", "3", "4"},
       "snippet",
       "rig (device) poses, [R|t] row-major"},
      {"frames_T_world_rig_qt",
       "<f8",
       {"F", "7"},
       "snippet",
       "the rig poses exactly as labeled (qw qx qy qz tx ty tz); the matrices derive from them"},
      {"T_rig_rgb_qt",
       "<f8",
       {"1", "7"},
       "snippet",
       "the RGB camera in the rig frame (qw qx qy qz tx ty tz), the VIN voxel grid's anchor"},
      {"gravity_world", "<f8", {"3"}, "snippet", "m/s^2"},
      {"occupancy_bounds", "<f8", {"2", "3"}, "snippet", "AABB of P_t: min row, max row"},
      {"T_world_reference",
       "<f8",
       {"3", "4"},
       "candidates",
       "last rig pose after RotateYawCw90 (LUF)"},
      {"reference_qt",
       "<f8",
       {"2", "7"},
       "candidates",
       "T_world_reference and T_world_sampling, exact (qw qx qy qz tx ty tz)"},
      {"shell_T_world_cam_qt",
       "<f8",
       {"S", "7"},
       "candidates",
       "every shell draw in draw order, RDF camera frame, exact (qw qx qy qz tx ty tz)"},
      {"shell_rejection",
       "|u1",
       {"S"},
       "candidates",
       "0 kept, 1 outside_occupancy_bounds, 2 too_close_to_mesh, 3 path_collision, 4 over_cap"},
      {"candidates_T_world_cam",
       "<f8",
       {"C", "3", "4"},
       "candidates",
       "kept candidates, RDF camera frame"},
      {"candidates_shell_index", "<i4", {"C"}, "candidates", "index in the oversampled shell"},
      {"candidates_valid", "|u1", {"C"}, "oracle", "label usable (reason in meta.json)"},
      {"rri", "<f8", {"C"}, "oracle", "oracle RRI, eq. 26"},
      {"chamfer_after", "<f8", {"C"}, "oracle", "CD(P_t u P_q), m^2"},
      {"accuracy_after", "<f8", {"C"}, "oracle", "accuracy of P_t u P_q, m^2"},
      {"completeness_after", "<f8", {"C"}, "oracle", "completeness of P_t u P_q, m^2"},
      {"candidates_num_points", "<i4", {"C"}, "oracle", "|P_q|"},
      {"candidates_hit_ratio", "<f4", {"C"}, "oracle", "valid pixels / camera pixels"},
      {"depths", "<f4", {"C", "H", "W"}, "depths", "candidate depth maps, z in m, 0 = invalid"},
      {"vin_T_world_voxel",
       "<f8",
       {"3", "4"},
       "vin_features",
       "voxel frame (x left, y forward, z down)"},
      {"vin_scene_field",
       "<f4",
       {"6", "V", "V", "V"},
       "vin_features",
       "occ_pr, occ_input, counts_norm, unknown, free, new_surface_prior; [channel][z][y][x]"},
      {"vin_semidense_stats",
       "<f4",
       {"C", "5"},
       "vin_features",
       "coverage, empty, visibility, depth mean, depth std"},
      {"vin_semidense_grid",
       "<f4",
       {"C", "3", "G", "G"},
       "vin_features",
       "occupancy, depth mean, depth std per bin"},
      {"vin_voxel_valid", "<f4", {"C"}, "vin_features", "counts_norm at the candidate centre"},
      {"vin_voxel_stats",
       "<f4",
       {"C", "5"},
       "vin_features",
       "projection statistics of the pooled voxel centres"},
      {"entity_uid", "<i8", {"E"}, "entities", "labeled entities' object uids, in uid order"},
      {"entity_T_world_object_qt",
       "<f8",
       {"E", "7"},
       "entities",
       "each entity's object frame, exact (qw qx qy qz tx ty tz)"},
      {"entity_box_in_object",
       "<f8",
       {"E", "2", "3"},
       "entities",
       "each entity's box in its object frame: min row, max row, m"},
      {"entity_rri",
       "<f8",
       {"C", "E"},
       "entities",
       "RRI_e per candidate and entity (0 where not ok; statuses in meta.json)"},
      {"rri_total", "<f8", {"C"}, "entities", "eq. 51: the weighted sum of RRI_e and RRI"},
  };
  return kFields;
}

const std::vector<std::string>& OptionalBlocks() {
  static const std::vector<std::string> kBlocks = {"depths", "vin_features", "entities"};
  return kBlocks;
}

bool IsCompressedBlock(const std::string& block) {
  return block == "depths" || block == "vin_features";
}

bool IsOptionalBlock(const std::string& block) {
  return std::find(OptionalBlocks().begin(), OptionalBlocks().end(), block) !=
         OptionalBlocks().end();
}

}  // namespace nbv::store

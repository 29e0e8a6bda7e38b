// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "aria/entities.h"
#include "aria/semidense.h"
#include "aria/snippet.h"
#include "aria/trajectory.h"
#include "geometry/camera_model.h"

namespace nbv::aria {

// ATEK-EFM WebDataset shards (docs/file_formats.md, "ATEK-EFM shards"): a directory with
// shards-0000.tar, shards-0001.tar, ... as ATEK's AtekWdsWriter writes them for the EFM model,
// each holding samples of 20 frames (`<key>.<field>` members: mtd# trajectory, msdpd# semi-dense
// points, mfcd#camera-rgb+ calibration, tensors saved with torch.save). Detected, as EFM3D does,
// by shards-0000.tar.
bool IsAtekDirectory(const std::string& directory);

struct AtekShards {
  std::string sequence_name;  // sequence_name.txt of the first sample, "" without one
  // One snippet per sample, in shard then member order, index = position. The conversions from
  // ATEK's conventions, all here: timestamps ns -> us (rounded to nearest), T_world_device [3,4]
  // float32 -> the nearest rotation (quaternion) and translation (the rig is the device, as
  // here), gravity_in_world as the snippet's gravity, the per-frame visible points merged into P_t
  // (a frame's single all-NaN point marks "no observation"; the same coordinates seen in several
  // frames are one point whose num_observations counts its appearances, and whose uncertainties
  // are the mean over its distinct (inv_dist_std, dist_std) values), ordered by (x, y, z); ATEK
  // stores no point uids, so a point's uid is its rank in that order.
  std::vector<Snippet> snippets;
  // The RGB camera of mfcd#camera-rgb+: Fisheye624 projection_params (already rescaled by ATEK to
  // the stored image size, read from the first frame's JPEG), camera_valid_radius, t_device_camera;
  // max solid angle: Aria's RGB default (1.0 rad). Every sample must carry the same.
  geometry::CameraCalibration rgb;
  // Every frame of every sample once (samples overlap), by timestamp, and every point once: uids
  // are ranks over all samples' points, so a point has the same uid in every snippet.
  std::vector<TrajectoryPose> poses;
  std::vector<SemidensePoint> points;
  // The objects of the samples' EFM ground truth (gt_data#efm_gt+<ts>+<camera>+{instance_ids,
  // object_dimensions, ts_world_object}.pth, category_names in gt_data.json when it lists one per
  // instance), in uid order: the box-centred frame ts_world_object (float32, taken to the nearest
  // rotation) and the box +-dimensions / 2 in it. An object seen in several samples must keep its
  // box (within 1 cm): a moving object is refused, as ReadEntities refuses dynamic ones.
  std::vector<Entity> entities;
};

// Reads every sample of every shard. Throws ParseError naming the shard, the sample key and the
// field for a missing member, a tensor of another dtype or shape, non-finite or non-rigid poses,
// lengths that do not add up, a truncated tar, a sample whose camera differs from the first's,
// poses, points and boxes beyond the world bound, or a box that is not finite with a positive
// extent or that moves.
AtekShards ReadAtekShards(const std::string& directory,
                          double world_bound_m = geometry::kMaxWorldCoordinateM);

}  // namespace nbv::aria

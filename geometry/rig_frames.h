// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <string>

#include "geometry/rigid3d.h"

namespace nbv::geometry {

// The up axis of ASE and MPS worlds (gravity (0, 0, -9.81)), and of a trajectory without gravity
// columns. Everything that levels a frame takes the snippet's own up (UpFromGravity), so that a
// world of another up axis (ADT's Y-up) labels as the same world rotated to Z-up.
inline const Eigen::Vector3d kWorldUp(0.0, 0.0, 1.0);

// Gravity vectors outside [0.5 g, 2 g] are refused as corrupt (a zero, NaN or mis-scaled gravity
// column): a device at rest or walking measures 1 g in the world frame.
inline constexpr double kMinGravityNorm = 4.9;
inline constexpr double kMaxGravityNorm = 19.6;
bool IsPlausibleGravity(const Eigen::Vector3d& gravity_world);
// World up, -gravity normalised. Throws ConfigError for an implausible gravity.
Eigen::Vector3d UpFromGravity(const Eigen::Vector3d& gravity_world);

// The world bound: coordinates beyond it (m, any axis) are refused as corrupt by every reader
// (trajectory positions, semi-dense points, mesh vertices, ATEK poses and points). The default
// of `scene.world_bound_m`: no indoor capture spans 10 km, and a stray 1e30 would silently
// dominate bounds and crops.
inline constexpr double kMaxWorldCoordinateM = 1e4;
// True when |x|, |y| or |z| exceeds `bound_m` (NaN is not outside: callers check finiteness).
inline bool OutsideWorld(const Eigen::Vector3d& p, double bound_m) {
  return p.cwiseAbs().maxCoeff() > bound_m;
}
// "coordinate <v> m is beyond the world bound of <bound> m (scene.world_bound_m)".
std::string OutsideWorldMessage(double value, double bound_m);

// The fixed rig-basis correction of the paper (appendix XVI-A) and the original code
// (`utils/frames.py::rotate_yaw_cw90`): a local twist of +90 deg about the pose's own +Z
// (forward) axis, T' = (R * Rz(+90deg), t). On a raw Aria device frame (x down, y left,
// z forward) it gives x' = left, y' = up, z' = forward (LUF), the frame candidates are sampled in.
// Despite the name it is a roll. Apply it at most once on any path: this function is the only
// place in the project that applies it (candidate generation and VIN features both call it).
Rigid3d RotateYawCw90(const Rigid3d& T_world_frame);
// The inverse correction, (R * Rz(-90deg), t).
Rigid3d UndoRotateYawCw90(const Rigid3d& T_world_frame);

// Gravity alignment of a LUF pose (original `_gravity_align_pose`): keep the translation and the
// heading, remove pitch and roll. The forward axis (+Z column) is projected onto the horizontal
// plane, then x = up x z and y = z x x, so the result's +Y is `up` (a unit vector). If the forward
// axis is vertical, the heading comes from left x up, and as a last resort from world +X.
Rigid3d GravityAlign(const Rigid3d& T_world_frame, const Eigen::Vector3d& up);

}  // namespace nbv::geometry

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/scene.h"

namespace nbv::aria {

// Writes `scene` as an Aria MPS SLAM output folder, <dir>/slam/ (docs/file_formats.md): the
// closed-loop trajectory resampled to `trajectory_rate_hz` (MPS: 1 kHz; positions interpolated
// linearly, rotations by slerp, velocities from the resampled motion, gravity (0, 0, -9.81)),
// semidense_points.csv.gz and semidense_observations.csv.gz with MPS's column names, and
// online_calibration.jsonl (one line per second of the recording, the scene's cameras). No mesh:
// a real recording has none. Every file is written atomically. The scene loads back with the same
// cameras, points and observations and, resampled to 10 Hz, the same frames.
void WriteMpsLayout(const AriaScene& scene,
                    const std::string& dir,
                    double trajectory_rate_hz = 1000);

}  // namespace nbv::aria

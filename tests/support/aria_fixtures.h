// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace nbv::testing {

// Small Aria scenes written to disk for reader, snippet and CLI tests. The geometry is simple
// enough to know every expected figure by hand:
//  - the device moves along world +X at 1.6 m height, looking along +Y (raw Aria frame: x down,
//    y left, z forward), 0.1 m per frame;
//  - num_points points lie on the wall y = 3; point i (uid 1000 + i) is observed at frames
//    i % num_frames and (i + 1) % num_frames by two cameras; the last point duplicates the
//    coordinates of the first (an exact duplicate with another uid);
//  - the mesh is a closed 8 x 6 x 3 m box room (12 triangles).
struct FixtureOptions {
  int num_frames = 45;
  int num_points = 60;
  bool with_observations = true;
  bool with_mesh = true;
};

// ASE layout: trajectory.csv (10 columns), semidense_points.csv.gz,
// semidense_observations.csv.gz, scene_ply_<id>.ply. dir's last component is the scene id.
void WriteAseFixture(const std::string& dir, const FixtureOptions& options = {});

// MPS layout under dir/slam/: closed_loop_trajectory.csv at 1 kHz with the 20 documented columns
// (velocities left empty) plus undocumented extras, global_points.csv.gz (old name, with
// num_observations), semidense_observations.csv.gz and a Python-style online_calibration.jsonl.
void WriteMpsFixture(const std::string& dir, const FixtureOptions& options = {});

}  // namespace nbv::testing

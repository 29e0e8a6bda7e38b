// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "scene_gen/floor_plan.h"
#include "scene_gen/furniture.h"
#include "scene_gen/mesh_builder.h"
#include "util/random.h"

namespace nbv::scene_gen {

struct SceneLayoutOptions {
  FloorPlanOptions floor_plan;
  FurnitureDetail furniture;
  double wall_max_edge_m = 1.0;   // walls, floor and ceiling: few large faces
  double door_clearance_m = 1.0;  // no furniture this deep on either side of a door
  // false: walls, floor, ceiling, doors and windows only, as ASE's layout-only meshes (the
  // shifted benchmark's empty rooms).
  bool furnished = true;

  bool Check(std::string* error) const;
};

// The static geometry of a generated scene.
struct SceneGeometry {
  FloorPlan plan;
  MeshBuilder builder;               // mesh, per-face materials, feature edges
  std::vector<SceneObject> objects;  // furniture and items
  std::vector<Eigen::AlignedBox2d>
      footprints;  // floor footprints of the furniture (walking obstacles)
};

// Lays out walls (with door and window openings), floor, ceiling and furniture: pieces that go
// against a wall, tables with chairs in large rooms, small items on tops, never interpenetrating
// and never within door_clearance_m of a door.
SceneGeometry BuildSceneGeometry(const SceneLayoutOptions& options, Rng* rng);

}  // namespace nbv::scene_gen

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"
#include "scene_gen/mesh_builder.h"
#include "util/random.h"

namespace nbv::scene_gen {

// A ground-truth object: class and oriented box (ADT convention: T_world_object and an AABB in
// the object frame).
struct SceneObject {
  int uid = 0;
  std::string class_name;
  geometry::Rigid3d T_world_object;
  Eigen::AlignedBox3d box_in_object;
};

enum class FurnitureKind {
  kTable,
  kCoffeeTable,
  kDesk,
  kChair,
  kSofa,
  kBed,
  kShelf,
  kCabinet,
  kLamp,
  kPlant,
  kBoxes
};
std::string ToString(FurnitureKind kind);

// Sizes of one piece of furniture, drawn from realistic ranges. Object frame: origin at the
// centre of the footprint on the floor, x across the width, y across the depth with the back at
// +y (the side that goes against a wall), z up.
struct FurnitureSpec {
  FurnitureKind kind = FurnitureKind::kTable;
  double width_m = 1.0, depth_m = 1.0, height_m = 1.0;
};
FurnitureSpec DrawFurniture(FurnitureKind kind, Rng* rng);

// How finely and how richly furniture is modelled.
struct FurnitureDetail {
  double max_edge_m = 0.06;  // triangle side limit on objects
  double clutter = 1.0;      // scales the number of small items (books, cups, bottles)
};

// Builds the furniture at T_world_object into the mesh, with small items on its surfaces, and
// appends the objects (the furniture first, then its items) with consecutive uids.
void BuildFurniture(const FurnitureSpec& spec,
                    const geometry::Rigid3d& T_world_object,
                    const FurnitureDetail& detail,
                    MeshBuilder* builder,
                    Rng* rng,
                    std::vector<SceneObject>* objects);

}  // namespace nbv::scene_gen

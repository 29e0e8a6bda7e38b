// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/scene_layout.h"

#include <algorithm>
#include <cmath>

#include "util/errors.h"
#include "util/options_check.h"

namespace nbv::scene_gen {
namespace {

using Eigen::AlignedBox2d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using geometry::Rigid3d;

// Wall pieces around the openings, as boxes in the wall's frame (x along, y across, z up).
void BuildWall(const Wall& wall, const FloorPlan& plan, double max_edge, MeshBuilder* builder) {
  const double t = plan.wall_thickness_m, height = plan.wall_height_m, length = wall.length();
  const Vector2d d = wall.direction();
  const Rigid3d T_world_wall(
      Eigen::Matrix3d(Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Vector3d::UnitZ())),
      Vector3d(wall.a.x(), wall.a.y(), 0.0));
  auto piece = [&](double s0, double s1, double z0, double z1) {
    if (s1 - s0 > 1e-6 && z1 - z0 > 1e-6) {
      builder->AddBox(T_world_wall,
                      Vector3d(s0, -t / 2, z0),
                      Vector3d(s1, t / 2, z1),
                      max_edge,
                      Material::kWall);
    }
  };
  double cursor = -t / 2;  // walls overlap at corners by half a thickness, closing them
  for (const Opening& opening : wall.openings) {
    piece(cursor, opening.s_min, 0, height);
    piece(opening.s_min, opening.s_max, 0, opening.z_min);
    piece(opening.s_min, opening.s_max, opening.z_max, height);
    cursor = opening.s_max;
  }
  piece(cursor, length + t / 2, 0, height);
}

bool Overlaps(const AlignedBox2d& box, const std::vector<AlignedBox2d>& others, double margin) {
  for (const AlignedBox2d& other : others) {
    AlignedBox2d grown = other;
    grown.min().array() -= margin;
    grown.max().array() += margin;
    if (grown.intersects(box)) return true;
  }
  return false;
}

// The pieces that go against the walls of a room of each kind.
std::vector<FurnitureKind> WallProgram(const std::string& kind, double clutter, Rng* rng) {
  using K = FurnitureKind;
  std::vector<FurnitureKind> program;
  if (kind == "living") {
    program = {K::kSofa, K::kShelf, K::kCabinet, K::kPlant, K::kLamp};
  } else if (kind == "kitchen") {
    program = {K::kCabinet, K::kCabinet, K::kShelf, K::kPlant};
  } else if (kind == "bedroom") {
    program = {K::kBed, K::kCabinet, K::kShelf, K::kLamp};
  } else {
    program = {K::kDesk, K::kShelf, K::kShelf, K::kCabinet, K::kPlant};
  }
  const int extras = static_cast<int>(std::round(clutter * rng->Uniform(1.0, 3.0)));
  for (int i = 0; i < extras; ++i) program.push_back(rng->Bernoulli(0.5) ? K::kBoxes : K::kPlant);
  return program;
}

}  // namespace

bool SceneLayoutOptions::Check(std::string* error) const {
  if (!floor_plan.Check(error)) return false;
  return OptionsCheck("SceneLayoutOptions", error)
      .Require(furniture.max_edge_m > 0.005,
               "furniture.max_edge_m",
               "max_edge_m > 0.005",
               furniture.max_edge_m)
      .Require(furniture.clutter >= 0 && furniture.clutter <= 4,
               "furniture.clutter",
               "0 <= clutter <= 4",
               furniture.clutter)
      .Require(wall_max_edge_m > 0.05, "wall_max_edge_m", "wall_max_edge_m > 0.05", wall_max_edge_m)
      .ok();
}

SceneGeometry BuildSceneGeometry(const SceneLayoutOptions& options, Rng* rng) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  SceneGeometry scene;
  scene.plan = GenerateFloorPlan(options.floor_plan, rng);
  const FloorPlan& plan = scene.plan;
  MeshBuilder& builder = scene.builder;
  const double t = plan.wall_thickness_m;

  for (const Wall& wall : plan.walls) BuildWall(wall, plan, options.wall_max_edge_m, &builder);
  const Vector2d size = plan.bounds.sizes();
  const Vector3d origin(plan.bounds.min().x() - t / 2, plan.bounds.min().y() - t / 2, 0.0);
  const Vector3d u(size.x() + t, 0, 0), v(0, size.y() + t, 0);
  builder.AddQuad(origin, u, v, options.wall_max_edge_m, Material::kFloor);
  builder.AddQuad(origin + Vector3d(0, 0, plan.wall_height_m),
                  v,
                  u,
                  options.wall_max_edge_m,
                  Material::kCeiling);

  if (!options.furnished) return scene;

  // Keep-out zones in front of and behind each door.
  std::vector<AlignedBox2d> keep_out;
  for (const Door& door : plan.doors) {
    const Vector2d along(-door.normal.y(), door.normal.x());
    const double half = 0.5 * options.floor_plan.door_width_m + 0.2;
    AlignedBox2d zone;
    for (const double s : {-half, half}) {
      for (const double n : {-options.door_clearance_m, options.door_clearance_m})
        zone.extend(door.centre + s * along + n * door.normal);
    }
    keep_out.push_back(zone);
  }

  for (const Room& room : plan.rooms) {
    AlignedBox2d inner = room.box;
    inner.min().array() += t / 2 + 0.02;
    inner.max().array() -= t / 2 + 0.02;
    auto try_place = [&](const FurnitureSpec& spec, const Vector2d& centre, double yaw) -> bool {
      const bool swapped = std::abs(std::sin(yaw)) > 0.5;
      const Vector2d half = 0.5 * (swapped ? Vector2d(spec.depth_m, spec.width_m)
                                           : Vector2d(spec.width_m, spec.depth_m));
      const AlignedBox2d footprint(centre - half, centre + half);
      if (!inner.contains(footprint) || Overlaps(footprint, scene.footprints, 0.08) ||
          Overlaps(footprint, keep_out, 0.0)) {
        return false;
      }
      const Rigid3d T_world_object(geometry::RotationZ(yaw), Vector3d(centre.x(), centre.y(), 0.0));
      BuildFurniture(spec, T_world_object, options.furniture, &builder, rng, &scene.objects);
      scene.footprints.push_back(footprint);
      return true;
    };

    // A table with chairs in the middle of large rooms (not bedrooms).
    const Vector2d room_size = inner.sizes();
    if (room.kind != "bedroom" && room_size.minCoeff() >= 3.4) {
      const FurnitureKind kind =
          room.kind == "living" ? FurnitureKind::kCoffeeTable : FurnitureKind::kTable;
      FurnitureSpec table = DrawFurniture(kind, rng);
      const Vector2d centre =
          inner.center() + Vector2d(rng->Uniform(-0.3, 0.3), rng->Uniform(-0.3, 0.3));
      if (try_place(table, centre, 0.0) && kind == FurnitureKind::kTable) {
        for (int side = 0; side < 4; ++side) {
          if (!rng->Bernoulli(0.8)) continue;
          const FurnitureSpec chair = DrawFurniture(FurnitureKind::kChair, rng);
          const double yaw = side * M_PI / 2;  // local +y (the back) points away from the table
          const Vector2d out(-std::sin(yaw), std::cos(yaw));
          const double reach =
              (side % 2 == 0 ? table.depth_m : table.width_m) / 2 + chair.depth_m / 2 - 0.05;
          AlignedBox2d before_chairs_table = scene.footprints.back();
          scene.footprints.pop_back();  // chairs tuck under the table
          try_place(chair, centre + reach * out, yaw);
          scene.footprints.push_back(before_chairs_table);
        }
      }
    }

    for (const FurnitureKind kind : WallProgram(room.kind, options.furniture.clutter, rng)) {
      const FurnitureSpec spec = DrawFurniture(kind, rng);
      for (int attempt = 0; attempt < 25; ++attempt) {
        // Side k of the room; the object's back (+y) faces that wall.
        const int side = static_cast<int>(rng->UniformInt(4));
        static const double kYaw[4] = {M_PI / 2, -M_PI / 2, M_PI, 0.0};  // -x, +x, -y, +y walls
        const double yaw = kYaw[side];
        Vector2d centre;
        const double inset = spec.depth_m / 2 + 0.01;
        if (side < 2) {
          centre.x() = side == 0 ? inner.min().x() + inset : inner.max().x() - inset;
          centre.y() = rng->Uniform(
              inner.min().y() + spec.width_m / 2,
              std::max(inner.min().y() + spec.width_m / 2, inner.max().y() - spec.width_m / 2));
        } else {
          centre.y() = side == 2 ? inner.min().y() + inset : inner.max().y() - inset;
          centre.x() = rng->Uniform(
              inner.min().x() + spec.width_m / 2,
              std::max(inner.min().x() + spec.width_m / 2, inner.max().x() - spec.width_m / 2));
        }
        if (try_place(spec, centre, yaw)) break;
      }
    }
  }
  return scene;
}

}  // namespace nbv::scene_gen

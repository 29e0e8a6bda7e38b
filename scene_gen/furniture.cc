// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/furniture.h"

#include <algorithm>
#include <cmath>

namespace nbv::scene_gen {
namespace {

using Eigen::Vector3d;
using geometry::Rigid3d;

Rigid3d Offset(const Rigid3d& T_world_object, const Vector3d& translation, double yaw = 0.0) {
  return T_world_object * Rigid3d(geometry::RotationZ(yaw), translation);
}

// Collects the parts of one object and records its bounding box.
class ObjectParts {
 public:
  ObjectParts(const Rigid3d& T_world_object, MeshBuilder* builder, double max_edge)
      : T_world_object_(T_world_object), builder_(builder), max_edge_(max_edge) {}

  void Box(const Vector3d& min, const Vector3d& max, Material material = Material::kFurniture) {
    builder_->AddBox(T_world_object_, min, max, max_edge_, material);
    box_.extend(min);
    box_.extend(max);
  }
  void Cylinder(const Vector3d& base,
                double r_bottom,
                double r_top,
                double height,
                int segments,
                Material material = Material::kFurniture) {
    builder_->AddFrustum(
        Offset(T_world_object_, base), r_bottom, r_top, 0.0, height, segments, max_edge_, material);
    const double r = std::max(r_bottom, r_top);
    box_.extend(base + Vector3d(-r, -r, 0));
    box_.extend(base + Vector3d(r, r, height));
  }
  void Sphere(const Vector3d& centre,
              double radius,
              int segments,
              Material material = Material::kFurniture) {
    builder_->AddSphere(T_world_object_ * centre, radius, segments, material);
    box_.extend(centre - Vector3d::Constant(radius));
    box_.extend(centre + Vector3d::Constant(radius));
  }
  SceneObject Finish(const std::string& class_name) const {
    SceneObject object;
    object.class_name = class_name;
    object.T_world_object = T_world_object_;
    object.box_in_object = box_;
    return object;
  }

 private:
  Rigid3d T_world_object_;
  MeshBuilder* builder_;
  double max_edge_;
  Eigen::AlignedBox3d box_;
};

void Legs(
    ObjectParts* parts, double width, double depth, double height, double inset, double radius) {
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      parts->Cylinder(Vector3d(sx * (width / 2 - inset), sy * (depth / 2 - inset), 0),
                      radius,
                      radius,
                      height,
                      10);
    }
  }
}

// Small items (cups, books, bottles, bowls) on a horizontal surface of the object, each its own
// object; positions are rejected when they overlap.
void ScatterItems(const Rigid3d& T_world_object,
                  double width,
                  double depth,
                  double surface_z,
                  double clutter,
                  const FurnitureDetail& detail,
                  MeshBuilder* builder,
                  Rng* rng,
                  std::vector<SceneObject>* objects) {
  const int count = static_cast<int>(std::round(clutter * width * depth * rng->Uniform(4.0, 9.0)));
  std::vector<Eigen::Vector3d> placed;  // x, y, radius
  for (int i = 0, attempts = 0; i < count && attempts < 8 * count; ++attempts) {
    const double radius = rng->Uniform(0.04, 0.1);
    const double x = rng->Uniform(-width / 2 + radius, width / 2 - radius);
    const double y = rng->Uniform(-depth / 2 + radius, depth / 2 - radius);
    if (std::any_of(placed.begin(), placed.end(), [&](const Eigen::Vector3d& p) {
          return std::hypot(p.x() - x, p.y() - y) < p.z() + radius + 0.02;
        })) {
      continue;
    }
    placed.emplace_back(x, y, radius);
    ++i;
    const Rigid3d T_world_item =
        Offset(T_world_object, Vector3d(x, y, surface_z), rng->Uniform(0, M_PI));
    ObjectParts item(T_world_item, builder, detail.max_edge_m / 2);
    const int type = static_cast<int>(rng->UniformInt(4));
    if (type == 0) {
      item.Cylinder(Vector3d::Zero(),
                    0.6 * radius,
                    0.7 * radius,
                    rng->Uniform(0.08, 0.12),
                    12,
                    Material::kClutter);
      objects->push_back(item.Finish("cup"));
    } else if (type == 1) {
      item.Box(Vector3d(-radius, -0.7 * radius, 0),
               Vector3d(radius, 0.7 * radius, rng->Uniform(0.02, 0.06)),
               Material::kClutter);
      objects->push_back(item.Finish("book"));
    } else if (type == 2) {
      const double r = 0.4 * radius;
      const double h = rng->Uniform(0.18, 0.3);
      item.Cylinder(Vector3d::Zero(), r, r, 0.7 * h, 10, Material::kClutter);
      item.Cylinder(Vector3d(0, 0, 0.7 * h), r, 0.3 * r, 0.3 * h, 10, Material::kClutter);
      objects->push_back(item.Finish("bottle"));
    } else {
      item.Cylinder(
          Vector3d::Zero(), 0.5 * radius, radius, rng->Uniform(0.05, 0.08), 14, Material::kClutter);
      objects->push_back(item.Finish("bowl"));
    }
  }
}

}  // namespace

std::string ToString(FurnitureKind kind) {
  switch (kind) {
    case FurnitureKind::kTable:
      return "table";
    case FurnitureKind::kCoffeeTable:
      return "coffee_table";
    case FurnitureKind::kDesk:
      return "desk";
    case FurnitureKind::kChair:
      return "chair";
    case FurnitureKind::kSofa:
      return "sofa";
    case FurnitureKind::kBed:
      return "bed";
    case FurnitureKind::kShelf:
      return "shelf";
    case FurnitureKind::kCabinet:
      return "cabinet";
    case FurnitureKind::kLamp:
      return "lamp";
    case FurnitureKind::kPlant:
      return "plant";
    case FurnitureKind::kBoxes:
      return "boxes";
  }
  return "object";
}

FurnitureSpec DrawFurniture(FurnitureKind kind, Rng* rng) {
  FurnitureSpec spec;
  spec.kind = kind;
  auto set = [&](double w0, double w1, double d0, double d1, double h0, double h1) {
    spec.width_m = rng->Uniform(w0, w1);
    spec.depth_m = rng->Uniform(d0, d1);
    spec.height_m = rng->Uniform(h0, h1);
  };
  switch (kind) {
    case FurnitureKind::kTable:
      set(1.0, 1.6, 0.7, 0.95, 0.72, 0.78);
      break;
    case FurnitureKind::kCoffeeTable:
      set(0.8, 1.2, 0.5, 0.7, 0.4, 0.48);
      break;
    case FurnitureKind::kDesk:
      set(1.1, 1.6, 0.6, 0.8, 0.72, 0.76);
      break;
    case FurnitureKind::kChair:
      set(0.42, 0.5, 0.42, 0.5, 0.85, 1.0);
      break;
    case FurnitureKind::kSofa:
      set(1.6, 2.2, 0.8, 0.95, 0.75, 0.9);
      break;
    case FurnitureKind::kBed:
      set(1.4, 1.8, 1.95, 2.1, 0.45, 0.55);
      break;
    case FurnitureKind::kShelf:
      set(0.8, 1.2, 0.3, 0.4, 1.5, 2.0);
      break;
    case FurnitureKind::kCabinet:
      set(0.6, 1.2, 0.4, 0.6, 0.8, 1.0);
      break;
    case FurnitureKind::kLamp:
      set(0.35, 0.45, 0.35, 0.45, 1.3, 1.6);
      break;
    case FurnitureKind::kPlant:
      set(0.4, 0.7, 0.4, 0.7, 0.6, 1.3);
      break;
    case FurnitureKind::kBoxes:
      set(0.4, 0.8, 0.35, 0.6, 0.3, 0.9);
      break;
  }
  return spec;
}

void BuildFurniture(const FurnitureSpec& spec,
                    const Rigid3d& T_world_object,
                    const FurnitureDetail& detail,
                    MeshBuilder* builder,
                    Rng* rng,
                    std::vector<SceneObject>* objects) {
  const double w = spec.width_m, d = spec.depth_m, h = spec.height_m;
  const size_t first = objects->size();
  ObjectParts parts(T_world_object, builder, detail.max_edge_m);
  double item_surface_z = -1.0;  // height of a top that gets small items, if any
  switch (spec.kind) {
    case FurnitureKind::kTable:
    case FurnitureKind::kCoffeeTable:
    case FurnitureKind::kDesk: {
      const double top = 0.035;
      parts.Box(Vector3d(-w / 2, -d / 2, h - top), Vector3d(w / 2, d / 2, h));
      Legs(&parts, w, d, h - top, 0.06, 0.025);
      if (spec.kind == FurnitureKind::kDesk) {
        // A monitor on a stand near the back.
        parts.Box(Vector3d(-0.05, d / 2 - 0.2, h), Vector3d(0.05, d / 2 - 0.12, h + 0.12));
        parts.Box(Vector3d(-0.28, d / 2 - 0.18, h + 0.1), Vector3d(0.28, d / 2 - 0.15, h + 0.42));
      }
      item_surface_z = h;
      break;
    }
    case FurnitureKind::kChair: {
      const double seat = 0.46;
      parts.Box(Vector3d(-w / 2, -d / 2, seat - 0.05), Vector3d(w / 2, d / 2, seat));
      parts.Box(Vector3d(-w / 2, d / 2 - 0.05, seat), Vector3d(w / 2, d / 2, h));
      Legs(&parts, w, d, seat - 0.05, 0.04, 0.018);
      break;
    }
    case FurnitureKind::kSofa: {
      const double seat = 0.42, arm = 0.18, back = 0.2;
      parts.Box(Vector3d(-w / 2, -d / 2, 0.05), Vector3d(w / 2, d / 2, seat - 0.12));
      const int cushions = w > 1.9 ? 3 : 2;
      const double cushion_width = (w - 2 * arm) / cushions;
      for (int c = 0; c < cushions; ++c) {
        const double x0 = -w / 2 + arm + c * cushion_width;
        parts.Box(Vector3d(x0 + 0.01, -d / 2, seat - 0.12),
                  Vector3d(x0 + cushion_width - 0.01, d / 2 - back, seat));
        parts.Box(Vector3d(x0 + 0.01, d / 2 - back - 0.12, seat),
                  Vector3d(x0 + cushion_width - 0.01, d / 2 - back, h - 0.05));
      }
      parts.Box(Vector3d(-w / 2, d / 2 - back, 0.05), Vector3d(w / 2, d / 2, h));
      for (const double side : {-1.0, 1.0}) {
        const double x0 = side < 0 ? -w / 2 : w / 2 - arm;
        parts.Box(Vector3d(x0, -d / 2, 0.05), Vector3d(x0 + arm, d / 2 - back, seat + 0.2));
      }
      Legs(&parts, w, d, 0.05, 0.05, 0.02);
      break;
    }
    case FurnitureKind::kBed: {
      parts.Box(Vector3d(-w / 2, -d / 2, 0.0), Vector3d(w / 2, d / 2, 0.3));
      parts.Box(Vector3d(-w / 2 + 0.03, -d / 2 + 0.03, 0.3),
                Vector3d(w / 2 - 0.03, d / 2 - 0.05, h));
      parts.Box(Vector3d(-w / 2, d / 2 - 0.05, 0.0), Vector3d(w / 2, d / 2, h + 0.5));  // headboard
      const int pillows = w > 1.5 ? 2 : 1;
      for (int p = 0; p < pillows; ++p) {
        const double x0 = -w / 2 + 0.1 + p * (w - 0.2) / pillows;
        parts.Box(Vector3d(x0 + 0.03, d / 2 - 0.5, h),
                  Vector3d(x0 + (w - 0.2) / pillows - 0.03, d / 2 - 0.1, h + 0.12));
      }
      parts.Box(Vector3d(-w / 2 + 0.02, -d / 2 + 0.02, h),
                Vector3d(w / 2 - 0.02, d / 2 - 0.7, h + 0.04));  // blanket
      break;
    }
    case FurnitureKind::kShelf: {
      const double board = 0.025;
      parts.Box(Vector3d(-w / 2, -d / 2, 0), Vector3d(-w / 2 + board, d / 2, h));
      parts.Box(Vector3d(w / 2 - board, -d / 2, 0), Vector3d(w / 2, d / 2, h));
      parts.Box(Vector3d(-w / 2, d / 2 - 0.01, 0), Vector3d(w / 2, d / 2, h));
      const int levels = static_cast<int>(std::floor(h / 0.38));
      for (int level = 0; level <= levels; ++level) {
        const double z = level == levels ? h - board : level * (h - board) / levels;
        parts.Box(Vector3d(-w / 2 + board, -d / 2, z),
                  Vector3d(w / 2 - board, d / 2 - 0.01, z + board));
        if (level == levels) break;
        // A row of books and boxes on the board.
        const double space = (h - board) / levels - board - 0.03;
        double x = -w / 2 + board + 0.01;
        while (x < w / 2 - board - 0.05) {
          const double thickness = rng->Uniform(0.02, 0.06);
          if (rng->Bernoulli(0.15 / std::max(detail.clutter, 0.1))) {
            x += rng->Uniform(0.05, 0.2);  // a gap
            continue;
          }
          const double book_height = std::min(space, rng->Uniform(0.15, 0.3));
          const double book_depth = rng->Uniform(0.6, 0.9) * (d - 0.02);
          parts.Box(Vector3d(x, -d / 2 + 0.01, z + board),
                    Vector3d(std::min(x + thickness, w / 2 - board),
                             -d / 2 + 0.01 + book_depth,
                             z + board + book_height),
                    Material::kClutter);
          x += thickness + 0.003;
        }
      }
      break;
    }
    case FurnitureKind::kCabinet: {
      parts.Box(Vector3d(-w / 2, -d / 2, 0.05), Vector3d(w / 2, d / 2, h));
      parts.Box(Vector3d(-w / 2 + 0.02, -d / 2 + 0.02, 0),
                Vector3d(w / 2 - 0.02, d / 2 - 0.02, 0.05));
      const int doors = w > 0.9 ? 2 : 1;
      for (int door = 0; door < doors; ++door) {
        const double x = -w / 2 + (door + 0.5) * w / doors +
                         (doors == 2 ? (door == 0 ? 0.15 : -0.15) * w / 2 : 0.3 * w / 2);
        parts.Box(Vector3d(x - 0.01, -d / 2 - 0.03, h - 0.25), Vector3d(x + 0.01, -d / 2, h - 0.1));
      }
      item_surface_z = h;
      break;
    }
    case FurnitureKind::kLamp: {
      parts.Cylinder(Vector3d::Zero(), 0.15, 0.15, 0.03, 16);
      parts.Cylinder(Vector3d(0, 0, 0.03), 0.015, 0.015, h - 0.3, 8);
      parts.Cylinder(Vector3d(0, 0, h - 0.3), w / 2, w / 2 * 0.6, 0.3, 20);
      break;
    }
    case FurnitureKind::kPlant: {
      const double pot = 0.35 * std::min(w, d);
      parts.Cylinder(Vector3d::Zero(), 0.8 * pot, pot, 0.35, 16);
      const int blobs = 2 + static_cast<int>(rng->UniformInt(3));
      for (int b = 0; b < blobs; ++b) {
        const double radius = rng->Uniform(0.15, 0.25) * std::min(w, d) / 0.5;
        const Vector3d centre(rng->Uniform(-0.1, 0.1),
                              rng->Uniform(-0.1, 0.1),
                              rng->Uniform(0.45, std::max(0.5, h - radius)));
        parts.Sphere(centre, std::min(radius, std::min(w, d) / 2), 14, Material::kClutter);
      }
      break;
    }
    case FurnitureKind::kBoxes: {
      double z = 0;
      while (z < h - 0.1) {
        const double box_height = rng->Uniform(0.15, 0.35);
        const double shrink = z > 0 ? rng->Uniform(0.7, 0.95) : 1.0;
        parts.Box(Vector3d(-w / 2 * shrink, -d / 2 * shrink, z),
                  Vector3d(w / 2 * shrink, d / 2 * shrink, z + box_height));
        z += box_height;
      }
      break;
    }
  }
  objects->push_back(parts.Finish(ToString(spec.kind)));
  if (item_surface_z > 0) {
    ScatterItems(T_world_object,
                 w - 0.1,
                 d - 0.1,
                 item_surface_z,
                 detail.clutter,
                 detail,
                 builder,
                 rng,
                 objects);
  }
  for (size_t i = first; i < objects->size(); ++i) {
    (*objects)[i].uid = static_cast<int>(i) + 1;
  }
}

}  // namespace nbv::scene_gen

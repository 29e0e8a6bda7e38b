// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/rigid3d.h"
#include "geometry/triangle_mesh.h"

namespace nbv::scene_gen {

// Surface classes of the generated scene; they decide how much trackable texture a surface has.
enum class Material : uint8_t { kWall, kFloor, kCeiling, kFurniture, kClutter };
constexpr int kNumMaterials = 5;

// A straight geometric edge (a crease of a box, the rim of a cylinder): where a SLAM system finds
// points even on untextured surfaces.
struct FeatureEdge {
  Eigen::Vector3d a, b;
};

// Appends tessellated primitives to a triangle mesh. Faces are subdivided so that no triangle
// side exceeds max_edge_m: a real scene mesh has many small faces on objects and few large ones
// on walls, and the oracle's completeness term averages over faces.
class MeshBuilder {
 public:
  MeshBuilder() = default;

  // Box [min, max] in a local frame placed by T_world_local.
  void AddBox(const geometry::Rigid3d& T_world_local,
              const Eigen::Vector3d& min,
              const Eigen::Vector3d& max,
              double max_edge_m,
              Material material);
  // Frustum of a cone around the local +Z axis (radius_bottom at z_min, radius_top at z_max),
  // with caps; a cylinder when both radii are equal.
  void AddFrustum(const geometry::Rigid3d& T_world_local,
                  double radius_bottom,
                  double radius_top,
                  double z_min,
                  double z_max,
                  int segments,
                  double max_edge_m,
                  Material material);
  // A flat rectangle origin + a u + b v (a, b in [0, 1]); one-sided geometry, normal u x v.
  void AddQuad(const Eigen::Vector3d& origin,
               const Eigen::Vector3d& u,
               const Eigen::Vector3d& v,
               double max_edge_m,
               Material material);
  // UV sphere.
  void AddSphere(const Eigen::Vector3d& centre, double radius, int segments, Material material);

  const geometry::TriangleMesh& mesh() const { return mesh_; }
  const std::vector<Material>& face_materials() const { return face_materials_; }
  const std::vector<FeatureEdge>& feature_edges() const { return feature_edges_; }

 private:
  // A grid quad origin + [0,1]^2 (u, v) subdivided into nu x nv cells.
  void AddGrid(const Eigen::Vector3d& origin,
               const Eigen::Vector3d& u,
               const Eigen::Vector3d& v,
               int nu,
               int nv,
               Material material);
  uint32_t AddVertex(const Eigen::Vector3d& p);
  void AddTriangle(uint32_t a, uint32_t b, uint32_t c, Material material);

  geometry::TriangleMesh mesh_;
  std::vector<Material> face_materials_;
  std::vector<FeatureEdge> feature_edges_;
};

// Number of cells so that a side of length_m is cut into pieces of at most max_edge_m.
int Subdivisions(double length_m, double max_edge_m);

}  // namespace nbv::scene_gen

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

// A face of a curved primitive (a cylinder's or cone's side, a sphere) with the true surface
// normal at its corners: where the surface turns away from a camera, its outline against the
// background is a depth discontinuity that a tracker finds points on.
struct SmoothFace {
  uint32_t face;
  Eigen::Vector3f corner_normals[3];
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
  const std::vector<SmoothFace>& smooth_faces() const { return smooth_faces_; }

 private:
  // A grid quad origin + [0,1]^2 (u, v) subdivided into nu x nv cells.
  void AddGrid(const Eigen::Vector3d& origin,
               const Eigen::Vector3d& u,
               const Eigen::Vector3d& v,
               int nu,
               int nv,
               Material material);
  uint32_t AddVertex(const Eigen::Vector3d& p);
  // Returns false when the triangle is degenerate and was left out.
  bool AddTriangle(uint32_t a, uint32_t b, uint32_t c, Material material);
  // A triangle of a curved surface whose normal at vertex v is normals[v - first_vertex].
  void AddSmoothTriangle(uint32_t a,
                         uint32_t b,
                         uint32_t c,
                         const std::vector<Eigen::Vector3f>& normals,
                         uint32_t first_vertex,
                         Material material);

  geometry::TriangleMesh mesh_;
  std::vector<Material> face_materials_;
  std::vector<FeatureEdge> feature_edges_;
  std::vector<SmoothFace> smooth_faces_;
};

// Number of cells so that a side of length_m is cut into pieces of at most max_edge_m.
int Subdivisions(double length_m, double max_edge_m);

}  // namespace nbv::scene_gen

// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/mesh_builder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace nbv::scene_gen {

int Subdivisions(double length_m, double max_edge_m) {
  return std::max(1, static_cast<int>(std::ceil(length_m / max_edge_m - 1e-9)));
}

uint32_t MeshBuilder::AddVertex(const Eigen::Vector3d& p) {
  mesh_.vertices.push_back(p.cast<float>());
  return static_cast<uint32_t>(mesh_.vertices.size() - 1);
}

bool MeshBuilder::AddTriangle(uint32_t a, uint32_t b, uint32_t c, Material material) {
  const geometry::TriangleMesh::Face face = {a, b, c};
  if (geometry::IsDegenerate(mesh_, face)) return false;
  mesh_.faces.push_back(face);
  face_materials_.push_back(material);
  return true;
}

void MeshBuilder::AddSmoothTriangle(uint32_t a,
                                    uint32_t b,
                                    uint32_t c,
                                    const std::vector<Eigen::Vector3f>& normals,
                                    uint32_t first_vertex,
                                    Material material) {
  if (!AddTriangle(a, b, c, material)) return;
  smooth_faces_.push_back(
      {static_cast<uint32_t>(mesh_.faces.size() - 1),
       {normals[a - first_vertex], normals[b - first_vertex], normals[c - first_vertex]}});
}

void MeshBuilder::AddGrid(const Eigen::Vector3d& origin,
                          const Eigen::Vector3d& u,
                          const Eigen::Vector3d& v,
                          int nu,
                          int nv,
                          Material material) {
  const uint32_t first = static_cast<uint32_t>(mesh_.vertices.size());
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) AddVertex(origin + u * (double(i) / nu) + v * (double(j) / nv));
  }
  auto index = [&](int i, int j) { return first + static_cast<uint32_t>(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      AddTriangle(index(i, j), index(i + 1, j), index(i + 1, j + 1), material);
      AddTriangle(index(i, j), index(i + 1, j + 1), index(i, j + 1), material);
    }
  }
}

void MeshBuilder::AddQuad(const Eigen::Vector3d& origin,
                          const Eigen::Vector3d& u,
                          const Eigen::Vector3d& v,
                          double max_edge_m,
                          Material material) {
  AddGrid(origin,
          u,
          v,
          Subdivisions(u.norm(), max_edge_m),
          Subdivisions(v.norm(), max_edge_m),
          material);
}

void MeshBuilder::AddBox(const geometry::Rigid3d& T_world_local,
                         const Eigen::Vector3d& min,
                         const Eigen::Vector3d& max,
                         double max_edge_m,
                         Material material) {
  const Eigen::Vector3d size = max - min;
  const Eigen::Matrix3d R = T_world_local.RotationMatrix();
  const Eigen::Vector3d axis[3] = {R.col(0) * size.x(), R.col(1) * size.y(), R.col(2) * size.z()};
  const int n[3] = {Subdivisions(size.x(), max_edge_m),
                    Subdivisions(size.y(), max_edge_m),
                    Subdivisions(size.z(), max_edge_m)};
  const Eigen::Vector3d corner = T_world_local * min;
  // Each pair of opposite faces, wound so that normals point outwards.
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    AddGrid(corner, axis[j], axis[i], n[j], n[i], material);
    AddGrid(corner + axis[k], axis[i], axis[j], n[i], n[j], material);
  }
  // The 12 creases.
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    for (int corner_bits = 0; corner_bits < 4; ++corner_bits) {
      const Eigen::Vector3d start = corner +
                                    ((corner_bits & 1) ? axis[i] : Eigen::Vector3d::Zero()) +
                                    ((corner_bits & 2) ? axis[j] : Eigen::Vector3d::Zero());
      feature_edges_.push_back({start, start + axis[k]});
    }
  }
}

void MeshBuilder::AddFrustum(const geometry::Rigid3d& T_world_local,
                             double radius_bottom,
                             double radius_top,
                             double z_min,
                             double z_max,
                             int segments,
                             double max_edge_m,
                             Material material) {
  const int rings = Subdivisions(z_max - z_min, max_edge_m);
  const uint32_t first = static_cast<uint32_t>(mesh_.vertices.size());
  auto rim = [&](int ring, int s) {
    const double t = double(ring) / rings;
    const double radius = radius_bottom + t * (radius_top - radius_bottom);
    const double angle = 2.0 * M_PI * s / segments;
    return Eigen::Vector3d(
        radius * std::cos(angle), radius * std::sin(angle), z_min + t * (z_max - z_min));
  };
  // The side's outward normal leans up by the slope of the radius.
  const double slope = (radius_bottom - radius_top) / (z_max - z_min);
  const Eigen::Matrix3d R = T_world_local.RotationMatrix();
  std::vector<Eigen::Vector3f> normals;
  for (int ring = 0; ring <= rings; ++ring) {
    for (int s = 0; s < segments; ++s) {
      AddVertex(T_world_local * rim(ring, s));
      const double angle = 2.0 * M_PI * s / segments;
      normals.push_back((R * Eigen::Vector3d(std::cos(angle), std::sin(angle), slope).normalized())
                            .cast<float>());
    }
  }
  auto index = [&](int ring, int s) {
    return first + static_cast<uint32_t>(ring * segments + (s % segments));
  };
  for (int ring = 0; ring < rings; ++ring) {
    for (int s = 0; s < segments; ++s) {
      AddSmoothTriangle(
          index(ring, s), index(ring, s + 1), index(ring + 1, s + 1), normals, first, material);
      AddSmoothTriangle(
          index(ring, s), index(ring + 1, s + 1), index(ring + 1, s), normals, first, material);
    }
  }
  const uint32_t bottom = AddVertex(T_world_local * Eigen::Vector3d(0, 0, z_min));
  const uint32_t top = AddVertex(T_world_local * Eigen::Vector3d(0, 0, z_max));
  for (int s = 0; s < segments; ++s) {
    AddTriangle(bottom, index(0, s + 1), index(0, s), material);
    AddTriangle(top, index(rings, s), index(rings, s + 1), material);
    for (const int ring : {0, rings}) {
      feature_edges_.push_back({T_world_local * rim(ring, s), T_world_local * rim(ring, s + 1)});
    }
  }
}

void MeshBuilder::AddSphere(const Eigen::Vector3d& centre,
                            double radius,
                            int segments,
                            Material material) {
  const int rings = std::max(3, segments / 2);
  const uint32_t base = static_cast<uint32_t>(mesh_.vertices.size());
  const uint32_t north = AddVertex(centre + Eigen::Vector3d(0, 0, radius));
  const uint32_t first = static_cast<uint32_t>(mesh_.vertices.size());
  for (int ring = 1; ring < rings; ++ring) {
    const double polar = M_PI * ring / rings;
    for (int s = 0; s < segments; ++s) {
      const double azimuth = 2.0 * M_PI * s / segments;
      AddVertex(centre + radius * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                  std::sin(polar) * std::sin(azimuth),
                                                  std::cos(polar)));
    }
  }
  const uint32_t south = AddVertex(centre - Eigen::Vector3d(0, 0, radius));
  auto index = [&](int ring, int s) {
    return first + static_cast<uint32_t>((ring - 1) * segments + (s % segments));
  };
  std::vector<Eigen::Vector3f> normals;
  for (size_t v = base; v < mesh_.vertices.size(); ++v)
    normals.push_back(((mesh_.vertices[v].cast<double>() - centre) / radius).cast<float>());
  for (int s = 0; s < segments; ++s) {
    AddSmoothTriangle(north, index(1, s), index(1, s + 1), normals, base, material);
    AddSmoothTriangle(south, index(rings - 1, s + 1), index(rings - 1, s), normals, base, material);
    for (int ring = 1; ring + 1 < rings; ++ring) {
      AddSmoothTriangle(
          index(ring, s), index(ring + 1, s), index(ring + 1, s + 1), normals, base, material);
      AddSmoothTriangle(
          index(ring, s), index(ring + 1, s + 1), index(ring, s + 1), normals, base, material);
    }
  }
}

}  // namespace nbv::scene_gen

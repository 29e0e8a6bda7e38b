// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "geometry/triangle_mesh.h"

namespace nbv::geometry {

// All mesh queries of the project (ray casts, occlusion, closest points), served by one Embree 3
// BVH built once per mesh. Embree stays behind this pimpl so that its headers reach only
// mesh_raycaster.cc.
//
// Lifetime: the mesh must outlive the raycaster (its vertex and index arrays are shared, not
// copied). Thread-safety: all const methods may be called concurrently after construction.
// Determinism: a hit's distance depends only on the ray and the hit triangle, not on the BVH.
class MeshRaycaster {
 public:
  struct Hit {
    float distance = 0.0f;  // along the (unit) ray direction, m
    uint32_t face = 0;
  };
  struct ClosestPoint {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double squared_distance = 0.0;
    uint32_t face = 0;
  };
  // Rays are cast in packets of this many.
  static constexpr int kPacketSize = 16;

  // Throws CheckError for invalid face indices. An empty mesh gives a raycaster that never hits.
  explicit MeshRaycaster(const TriangleMesh& mesh);
  ~MeshRaycaster();
  MeshRaycaster(const MeshRaycaster&) = delete;
  MeshRaycaster& operator=(const MeshRaycaster&) = delete;

  // First hit along origin + t * direction for t in [t_near, t_far]; direction must be unit.
  std::optional<Hit> Intersect(const Eigen::Vector3f& origin,
                               const Eigen::Vector3f& direction,
                               float t_near = 0.0f,
                               float t_far = std::numeric_limits<float>::infinity()) const;
  // Casts count rays that share one origin (a camera) in packets of kPacketSize; hits[i] is the
  // first hit of directions[i] (unit) within [t_near, t_far], or distance = +inf when none.
  void IntersectFromOrigin(const Eigen::Vector3f& origin,
                           const Eigen::Vector3f* directions,
                           size_t count,
                           float t_near,
                           float t_far,
                           Hit* hits) const;
  // Whether anything is hit along the ray within [t_near, t_far].
  bool Occluded(const Eigen::Vector3f& origin,
                const Eigen::Vector3f& direction,
                float t_near,
                float t_far) const;
  // The closest point of the mesh to p within max_distance (exact point-triangle distances in
  // double), or nullopt when no triangle is that close.
  // With `face_subset`, only faces f with (*face_subset)[f] >= 0 count (one entry per face).
  std::optional<ClosestPoint> Closest(const Eigen::Vector3d& p,
                                      double max_distance = std::numeric_limits<double>::infinity(),
                                      const std::vector<int32_t>* face_subset = nullptr) const;
  // Distance from p to the mesh (+inf for an empty mesh).
  double Distance(const Eigen::Vector3d& p) const;
  // Unit normal of a face, right-hand rule on its winding (asked for only where it matters:
  // computing it for every hit cost the renderer ~5 %).
  Eigen::Vector3f FaceNormal(uint32_t face) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Impl;
  const TriangleMesh& mesh_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::geometry

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace nbv::geometry {

// The point of triangle (a, b, c) closest to p, exactly (Ericson, Real-Time Collision Detection,
// 5.1.5: Voronoi regions of vertices, edges and face). Degenerate triangles (collinear or
// coincident vertices) are handled: the result is the closest point of the degenerate segment or
// vertex. Unlike PyTorch3D's point_face_distance (which the original inherits), there is no
// small-area shortcut that treats tiny triangles as their vertices only.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p,
                                       const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

inline double PointTriangleSquaredDistance(const Eigen::Vector3d& p,
                                           const Eigen::Vector3d& a,
                                           const Eigen::Vector3d& b,
                                           const Eigen::Vector3d& c) {
  return (ClosestPointOnTriangle(p, a, b, c) - p).squaredNorm();
}

// One triangle asked against many points (the oracle's completeness term asks each face against
// thousands): its edges and its degeneracy are computed once. The same arithmetic as the functions
// above (one implementation serves both), so the results are bit-identical.
class Triangle {
 public:
  Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

  Eigen::Vector3d ClosestPoint(const Eigen::Vector3d& p) const;
  double SquaredDistance(const Eigen::Vector3d& p) const {
    return (ClosestPoint(p) - p).squaredNorm();
  }

 private:
  Eigen::Vector3d a_, b_, c_, ab_, ac_;
  bool degenerate_;
};

}  // namespace nbv::geometry

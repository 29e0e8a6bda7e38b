// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "geometry/mesh_raycaster.h"
#include "oracle/mesh_crop.h"
#include "oracle/point_cloud_tree.h"

namespace nbv::oracle {

// The two directional terms of the point <-> mesh Chamfer distance (paper eqs. 22-24), with
// squared Euclidean point-triangle distances:
//   accuracy     A = 1/|P| sum_p min_f d(p, f)^2
//   completeness C = 1/|F| sum_f min_p d(p, f)^2,   CD = A + C.
struct ChamferTerms {
  double accuracy = 0.0;
  double completeness = 0.0;
  int64_t num_points = 0;
  double chamfer() const { return accuracy + completeness; }
};

// RRI (eq. 26) with the original's stabiliser: (before - after) / max(before, 1e-12).
double RelativeReconstructionImprovement(double chamfer_before, double chamfer_after);

// Scores candidate point clouds P_q against a snippet's base cloud P_t and the cropped mesh,
// exactly, sharing the work all candidates have in common (docs/oracle.md):
//  - the per-point accuracy terms of P_t and their sum are computed once;
//  - completeness of the union per face is min(d(f, P_t), d(f, P_q)); d(f, P_t) is computed once
//    and bounds the search in P_q's k-d tree, so faces that P_q cannot improve cost one box test;
//    the faces are prepared for the searches once (PreparedTriangle), and a point within 10 um of
//    a face settles its search (PointCloudTree::kTouchingSquaredDistance);
//  - a rendered point lies on the face it was cast against, which gives its accuracy term to
//    floating-point noise (< 1e-10 m^2 per point) or bounds its closest-face search.
// Sums are in double and in index order, so results do not depend on num_threads.
// The crop must outlive the scorer.
class RriScorer {
 public:
  // Throws CheckError for an empty crop or an empty base cloud (callers report those as invalid
  // snippets before constructing a scorer).
  // `source_raycaster` (optional): a raycaster of the mesh the crop was cut from; its
  // closest-point queries, restricted to the crop's faces, give the same distances as a BVH built
  // over the crop, without building one per snippet (~15 ms).
  RriScorer(const CroppedMesh& crop,
            const std::vector<Eigen::Vector3f>& base_points,
            int num_threads,
            const geometry::MeshRaycaster* source_raycaster = nullptr);
  ~RriScorer();

  const ChamferTerms& before() const { return before_; }
  // Wall time of the shared work, by direction.
  double base_point_to_mesh_ms() const { return base_point_to_mesh_ms_; }
  double base_mesh_to_points_ms() const { return base_mesh_to_points_ms_; }

  // Chamfer terms of P_t u P_q. `source_faces` (optional, same length as points) names the face
  // of the *source* mesh each rendered point was cast against.
  ChamferTerms After(const std::vector<Eigen::Vector3f>& candidate_points,
                     const std::vector<uint32_t>* source_faces = nullptr) const;

  // The two halves of After(), for callers that time or schedule the directions separately:
  // After() = Combine(candidate_points.size(), AccuracySum(...), CompletenessSum(...)).
  double AccuracySum(const std::vector<Eigen::Vector3f>& candidate_points,
                     const std::vector<uint32_t>* source_faces = nullptr) const;
  double CompletenessSum(const std::vector<Eigen::Vector3f>& candidate_points) const;
  ChamferTerms Combine(size_t num_candidate_points,
                       double accuracy_sum,
                       double completeness_sum) const;

  // Makes P_t u P_q the base cloud, for a reconstruction that grows (the planner's R_k): afterwards
  // before() is bit-identical to After(points, source_faces) called just before, and the work
  // costs what one After() costs instead of rebuilding the scorer over the whole cloud.
  void Add(const std::vector<Eigen::Vector3f>& points,
           const std::vector<uint32_t>* source_faces = nullptr);
  // d(p, crop)^2 of every base point, in order (precision at a threshold reads them).
  const std::vector<double>& point_squared_distances() const { return point_distance_; }

 private:
  double PointSquaredDistance(const Eigen::Vector3f& point, int32_t crop_face_hint) const;

  const CroppedMesh& crop_;
  std::unique_ptr<geometry::MeshRaycaster> own_raycaster_;  // over the crop, without a source
  const geometry::MeshRaycaster* raycaster_ = nullptr;
  const std::vector<int32_t>* raycaster_faces_ = nullptr;  // the crop's faces of the source's
  double PointHintedSquaredDistance(const Eigen::Vector3f& point,
                                    const std::vector<uint32_t>* source_faces,
                                    size_t index) const;

  std::vector<PreparedTriangle> faces_;     // the crop's faces, prepared once for all searches
  std::vector<double> point_distance_;      // d(p, crop)^2 per base point
  std::vector<double> base_face_distance_;  // d(f, P_t)^2 per crop face
  double base_accuracy_sum_ = 0.0;
  double base_completeness_sum_ = 0.0;
  double base_point_to_mesh_ms_ = 0.0;
  double base_mesh_to_points_ms_ = 0.0;
  ChamferTerms before_;
  int num_threads_;
};

// Brute-force Chamfer terms, O(|P| |F|): the reference the tests compare the scorer with.
ChamferTerms BruteForceChamfer(const std::vector<Eigen::Vector3f>& points,
                               const geometry::TriangleMesh& mesh);

}  // namespace nbv::oracle

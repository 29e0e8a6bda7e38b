// SPDX-License-Identifier: Apache-2.0
#include "oracle/rri_scorer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "geometry/point_triangle.h"
#include "util/check.h"
#include "util/parallel.h"

namespace nbv::oracle {
namespace {

constexpr size_t kChunk = 256;  // points or faces per scheduling unit

Eigen::Vector3d Vertex(const geometry::TriangleMesh& mesh, size_t face, int k) {
  return mesh.vertices[mesh.faces[face][k]].cast<double>();
}

}  // namespace

double RelativeReconstructionImprovement(double chamfer_before, double chamfer_after) {
  return (chamfer_before - chamfer_after) / std::max(chamfer_before, 1e-12);
}

RriScorer::RriScorer(const CroppedMesh& crop,
                     const std::vector<Eigen::Vector3f>& base_points,
                     int num_threads,
                     const geometry::MeshRaycaster* source_raycaster)
    : crop_(crop), num_threads_(std::max(1, num_threads)) {
  NBV_CHECK(crop.mesh.num_faces() > 0) << "empty crop";
  NBV_CHECK(!base_points.empty()) << "empty base point cloud";
  if (source_raycaster != nullptr) {
    NBV_CHECK(source_raycaster->mesh().num_faces() == crop.crop_face_of_face.size())
        << "the source raycaster is not of the mesh the crop was cut from";
    raycaster_ = source_raycaster;
    raycaster_faces_ = &crop.crop_face_of_face;
  } else {
    own_raycaster_ = std::make_unique<geometry::MeshRaycaster>(crop.mesh);
    raycaster_ = own_raycaster_.get();
  }

  auto start = std::chrono::steady_clock::now();
  point_distance_.resize(base_points.size());
  ParallelFor(
      base_points.size(),
      num_threads_,
      [&](size_t i) {
        point_distance_[i] = PointSquaredDistance(base_points[i], CroppedMesh::kNotInCrop);
      },
      kChunk);
  for (const double d : point_distance_) base_accuracy_sum_ += d;
  base_point_to_mesh_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  start = std::chrono::steady_clock::now();

  const geometry::TriangleMesh& mesh = crop.mesh;
  faces_.resize(mesh.num_faces());
  ParallelFor(
      mesh.num_faces(),
      num_threads_,
      [&](size_t f) {
        faces_[f] = PreparedTriangle(Vertex(mesh, f, 0), Vertex(mesh, f, 1), Vertex(mesh, f, 2));
      },
      kChunk);
  const PointCloudTree tree(base_points);
  base_face_distance_.resize(mesh.num_faces());
  ParallelFor(
      mesh.num_faces(),
      num_threads_,
      [&](size_t f) { base_face_distance_[f] = tree.NearestSquaredDistance(faces_[f]); },
      kChunk);
  for (const double d : base_face_distance_) base_completeness_sum_ += d;
  base_mesh_to_points_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  before_.num_points = static_cast<int64_t>(base_points.size());
  before_.accuracy = base_accuracy_sum_ / before_.num_points;
  before_.completeness = base_completeness_sum_ / static_cast<double>(mesh.num_faces());
}

RriScorer::~RriScorer() = default;

double RriScorer::PointSquaredDistance(const Eigen::Vector3f& point, int32_t crop_face_hint) const {
  const Eigen::Vector3d p = point.cast<double>();
  if (crop_face_hint != CroppedMesh::kNotInCrop) {
    // A rendered point lies on the face it was cast against, up to float rounding: its distance to
    // that face bounds the true minimum from above, and the true minimum is >= 0, so within 10 um
    // (the rule the completeness searches use too) the bound is the answer to floating-point noise
    // (the scorer tests check it against full queries). Farther points (a face shared with the
    // crop only partly) get the exact search bounded by the hint.
    const double bound = faces_[crop_face_hint].exact().SquaredDistance(p);
    if (bound <= PointCloudTree::kTouchingSquaredDistance) return bound;
    const auto closest = raycaster_->Closest(p, std::sqrt(bound) + 1e-9, raycaster_faces_);
    return closest ? std::min(bound, closest->squared_distance) : bound;
  }
  // Most points lie close to the surface: a small search radius first is much cheaper, and exact
  // whenever it finds a face; otherwise search without a bound.
  constexpr double kFirstRadius = 0.05;
  if (const auto near = raycaster_->Closest(p, kFirstRadius, raycaster_faces_))
    return near->squared_distance;
  const auto closest =
      raycaster_->Closest(p, std::numeric_limits<double>::infinity(), raycaster_faces_);
  return closest ? closest->squared_distance : 0.0;
}

ChamferTerms RriScorer::After(const std::vector<Eigen::Vector3f>& candidate_points,
                              const std::vector<uint32_t>* source_faces) const {
  return Combine(candidate_points.size(),
                 AccuracySum(candidate_points, source_faces),
                 CompletenessSum(candidate_points));
}

double RriScorer::PointHintedSquaredDistance(const Eigen::Vector3f& point,
                                             const std::vector<uint32_t>* source_faces,
                                             size_t index) const {
  const int32_t hint =
      source_faces != nullptr && (*source_faces)[index] < crop_.crop_face_of_face.size()
          ? crop_.crop_face_of_face[(*source_faces)[index]]
          : CroppedMesh::kNotInCrop;
  return PointSquaredDistance(point, hint);
}

double RriScorer::AccuracySum(const std::vector<Eigen::Vector3f>& candidate_points,
                              const std::vector<uint32_t>* source_faces) const {
  NBV_CHECK(source_faces == nullptr || source_faces->size() == candidate_points.size())
      << "source_faces must match the points";
  double sum = 0.0;
  for (size_t i = 0; i < candidate_points.size(); ++i)
    sum += PointHintedSquaredDistance(candidate_points[i], source_faces, i);
  return sum;
}

double RriScorer::CompletenessSum(const std::vector<Eigen::Vector3f>& candidate_points) const {
  if (candidate_points.empty()) return base_completeness_sum_;
  const PointCloudTree tree(candidate_points);
  double sum = 0.0;
  for (size_t f = 0; f < faces_.size(); ++f)
    sum += tree.NearestSquaredDistance(faces_[f], base_face_distance_[f]);
  return sum;
}

void RriScorer::Add(const std::vector<Eigen::Vector3f>& points,
                    const std::vector<uint32_t>* source_faces) {
  NBV_CHECK(source_faces == nullptr || source_faces->size() == points.size())
      << "source_faces must match the points";
  if (points.empty()) return;
  // The same values summed in the same order as AccuracySum / CompletenessSum + Combine.
  std::vector<double> distance(points.size());
  ParallelFor(
      points.size(),
      num_threads_,
      [&](size_t i) { distance[i] = PointHintedSquaredDistance(points[i], source_faces, i); },
      kChunk);
  double accuracy_sum = 0.0;
  for (const double d : distance) accuracy_sum += d;
  point_distance_.insert(point_distance_.end(), distance.begin(), distance.end());

  const PointCloudTree tree(points);
  ParallelFor(
      faces_.size(),
      num_threads_,
      [&](size_t f) {
        base_face_distance_[f] = tree.NearestSquaredDistance(faces_[f], base_face_distance_[f]);
      },
      kChunk);
  double completeness_sum = 0.0;
  for (const double d : base_face_distance_) completeness_sum += d;

  before_ = Combine(points.size(), accuracy_sum, completeness_sum);
  base_accuracy_sum_ += accuracy_sum;
  base_completeness_sum_ = completeness_sum;
}

ChamferTerms RriScorer::Combine(size_t num_candidate_points,
                                double accuracy_sum,
                                double completeness_sum) const {
  if (num_candidate_points == 0) return before_;
  ChamferTerms after;
  after.num_points = before_.num_points + static_cast<int64_t>(num_candidate_points);
  after.accuracy = (base_accuracy_sum_ + accuracy_sum) / static_cast<double>(after.num_points);
  after.completeness = completeness_sum / static_cast<double>(crop_.mesh.num_faces());
  return after;
}

ChamferTerms BruteForceChamfer(const std::vector<Eigen::Vector3f>& points,
                               const geometry::TriangleMesh& mesh) {
  ChamferTerms terms;
  terms.num_points = static_cast<int64_t>(points.size());
  std::vector<double> face_best(mesh.num_faces(), std::numeric_limits<double>::infinity());
  double accuracy_sum = 0;
  for (const Eigen::Vector3f& point : points) {
    const Eigen::Vector3d p = point.cast<double>();
    double best = std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < mesh.num_faces(); ++f) {
      const double d = geometry::PointTriangleSquaredDistance(
          p, Vertex(mesh, f, 0), Vertex(mesh, f, 1), Vertex(mesh, f, 2));
      best = std::min(best, d);
      face_best[f] = std::min(face_best[f], d);
    }
    accuracy_sum += best;
  }
  double completeness_sum = 0;
  for (const double d : face_best) completeness_sum += d;
  terms.accuracy = points.empty() ? 0.0 : accuracy_sum / points.size();
  terms.completeness = mesh.num_faces() == 0 ? 0.0 : completeness_sum / mesh.num_faces();
  return terms;
}

}  // namespace nbv::oracle

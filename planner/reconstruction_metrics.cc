// SPDX-License-Identifier: Apache-2.0
#include "planner/reconstruction_metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "oracle/point_cloud_tree.h"
#include "util/check.h"
#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/parallel.h"
#include "util/random.h"

namespace nbv::planner {
namespace {

constexpr size_t kChunk = 256;

// Area-weighted uniform samples of a mesh's surface: a face by its area, then a uniform point of it
// (the square-root parametrisation). Degenerate faces are never drawn.
std::vector<Eigen::Vector3f> SampleSurface(const geometry::TriangleMesh& mesh,
                                           double samples_per_m2,
                                           int max_samples,
                                           uint64_t seed) {
  std::vector<double> cumulative_area(mesh.num_faces());
  double total = 0.0;
  for (size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.vertices[mesh.faces[f][0]].cast<double>(),
                          b = mesh.vertices[mesh.faces[f][1]].cast<double>(),
                          c = mesh.vertices[mesh.faces[f][2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative_area[f] = total;
  }
  std::vector<Eigen::Vector3f> samples;
  if (!(total > 0)) return samples;
  const int count = static_cast<int>(
      std::clamp(std::ceil(total * samples_per_m2), 1.0, static_cast<double>(max_samples)));
  samples.reserve(count);
  Rng rng(seed);
  for (int i = 0; i < count; ++i) {
    const double pick = rng.Uniform() * total;
    const size_t f =
        std::min<size_t>(std::upper_bound(cumulative_area.begin(), cumulative_area.end(), pick) -
                             cumulative_area.begin(),
                         mesh.num_faces() - 1);
    const double r1 = std::sqrt(rng.Uniform()), r2 = rng.Uniform();
    const Eigen::Vector3d a = mesh.vertices[mesh.faces[f][0]].cast<double>(),
                          b = mesh.vertices[mesh.faces[f][1]].cast<double>(),
                          c = mesh.vertices[mesh.faces[f][2]].cast<double>();
    samples.push_back(((1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c).cast<float>());
  }
  return samples;
}

}  // namespace

bool MetricsOptions::Check(std::string* error) const {
  try {
    Box();
  } catch (const ConfigError& bad_box) {
    *error = bad_box.what();
    return false;
  }
  return OptionsCheck("MetricsOptions", error)
      .Require(fscore_threshold_m > 0,
               "fscore_threshold_m",
               "fscore_threshold_m > 0",
               fscore_threshold_m)
      .Require(recall_samples_per_m2 > 0,
               "recall_samples_per_m2",
               "recall_samples_per_m2 > 0",
               recall_samples_per_m2)
      .Require(max_recall_samples >= 1,
               "max_recall_samples",
               "max_recall_samples >= 1",
               max_recall_samples)
      .ok();
}

std::optional<Eigen::AlignedBox3d> MetricsOptions::Box() const {
  if (box.empty()) return std::nullopt;
  std::vector<double> values;
  std::stringstream stream(box);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const std::optional<double> value = ParseDouble(item);
    if (!value || !std::isfinite(*value)) {
      throw ConfigError("planner.metrics.box = '" + box + "': '" + item + "' is not a number");
    }
    values.push_back(*value);
  }
  if (values.size() != 6) {
    throw ConfigError("planner.metrics.box = '" + box +
                      "': expected six numbers xmin,ymin,zmin,xmax,ymax,zmax");
  }
  const Eigen::Vector3d low(values[0], values[1], values[2]), high(values[3], values[4], values[5]);
  if (!(low.array() < high.array()).all()) {
    throw ConfigError("planner.metrics.box = '" + box + "': every min must be below its max");
  }
  return Eigen::AlignedBox3d(low, high);
}

void RegisterParameters(MetricsOptions* options, ParameterSet* parameters) {
  parameters->Add("planner.metrics.fscore_threshold_m",
                  &options->fscore_threshold_m,
                  "tau of precision, recall and F-score (m)");
  parameters->Add("planner.metrics.recall_samples_per_m2",
                  &options->recall_samples_per_m2,
                  "Surface samples of the evaluation region per m^2 (recall)");
  parameters->Add("planner.metrics.max_recall_samples",
                  &options->max_recall_samples,
                  "At most this many surface samples");
  parameters->Add("planner.metrics.box",
                  &options->box,
                  "Evaluation region: empty for the whole decimated mesh, or "
                  "xmin,ymin,zmin,xmax,ymax,zmax (m)");
}

EvaluationRegion::EvaluationRegion(const geometry::TriangleMesh& mesh,
                                   const MetricsOptions& options,
                                   uint64_t seed) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  Eigen::AlignedBox3d crop_box;
  if (const std::optional<Eigen::AlignedBox3d> box = options.Box()) {
    box_.emplace();
    box_->box = crop_box = *box;
  } else {
    for (const Eigen::Vector3f& v : mesh.vertices) crop_box.extend(v.cast<double>());
  }
  crop_ = oracle::CropMesh(mesh, crop_box);
  if (crop_.mesh.num_faces() == 0)
    throw ConfigError("the evaluation region (planner.metrics.box) holds no face of the mesh");
  SampleRegionSurface(options, seed);
}

EvaluationRegion::EvaluationRegion(const geometry::TriangleMesh& mesh,
                                   const oracle::EntityRegion& region,
                                   const MetricsOptions& options,
                                   uint64_t seed)
    : box_(region) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  crop_ = oracle::CropMesh(mesh, region.T_world_region, region.box);
  if (crop_.mesh.num_faces() == 0)
    throw ConfigError("the entity's region holds no face of the mesh");
  SampleRegionSurface(options, seed);
}

void EvaluationRegion::SampleRegionSurface(const MetricsOptions& options, uint64_t seed) {
  samples_ =
      SampleSurface(crop_.mesh, options.recall_samples_per_m2, options.max_recall_samples, seed);
  // The crop keeps whole faces that cross the region's border (a floor triangle metres long under
  // an object); their samples outside it could never be recalled by the points inside.
  if (box_) {
    samples_.erase(std::remove_if(samples_.begin(),
                                  samples_.end(),
                                  [this](const Eigen::Vector3f& s) { return !box_->Contains(s); }),
                   samples_.end());
  }
}

CapturedPoints EvaluationRegion::Select(CapturedPoints points) const {
  const bool with_faces = !points.faces.empty();
  NBV_CHECK(!with_faces || points.faces.size() == points.size()) << "faces must match the points";
  if (!box_) return points;
  CapturedPoints selected;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!box_->Contains(points.points_world[i])) continue;
    selected.points_world.push_back(points.points_world[i]);
    if (with_faces) selected.faces.push_back(points.faces[i]);
  }
  return selected;
}

ReconstructionEvaluator::ReconstructionEvaluator(const EvaluationRegion& region,
                                                 const std::vector<Eigen::Vector3f>& initial_points,
                                                 const MetricsOptions& options,
                                                 int num_threads)
    : region_(region),
      tau_squared_(options.fscore_threshold_m * options.fscore_threshold_m),
      num_threads_(num_threads) {
  const CapturedPoints inside = region.Select({initial_points, {}});
  if (inside.size() == 0)
    throw ConfigError("no point of the start reconstruction lies inside the evaluation region");
  scorer_ = std::make_unique<oracle::RriScorer>(region.crop(), inside.points_world, num_threads);
  sample_distance_.assign(region.surface_samples().size(), tau_squared_);
  UpdateRecall(inside.points_world);
}

ReconstructionEvaluator::~ReconstructionEvaluator() = default;

void ReconstructionEvaluator::Add(CapturedPoints captured) {
  const CapturedPoints inside = region_.Select(std::move(captured));
  if (inside.size() == 0) return;
  scorer_->Add(inside.points_world, &inside.faces);
  UpdateRecall(inside.points_world);
}

void ReconstructionEvaluator::UpdateRecall(const std::vector<Eigen::Vector3f>& points) {
  const oracle::PointCloudTree tree(points);
  const std::vector<Eigen::Vector3f>& samples = region_.surface_samples();
  ParallelFor(
      samples.size(),
      num_threads_,
      [&](size_t s) {
        // A degenerate triangle at the sample: its distance to the nearest point.
        const Eigen::Vector3d p = samples[s].cast<double>();
        sample_distance_[s] = tree.NearestSquaredDistance(p, p, p, sample_distance_[s]);
      },
      kChunk);
}

ReconstructionMetrics ReconstructionEvaluator::metrics() const {
  ReconstructionMetrics m;
  const oracle::ChamferTerms& terms = scorer_->before();
  m.accuracy = terms.accuracy;
  m.completeness = terms.completeness;
  m.chamfer = terms.chamfer();
  m.num_points = terms.num_points;
  const std::vector<double>& point_distance = scorer_->point_squared_distances();
  const auto close = [this](double d) { return d < tau_squared_; };
  m.precision =
      static_cast<double>(std::count_if(point_distance.begin(), point_distance.end(), close)) /
      static_cast<double>(point_distance.size());
  m.recall = sample_distance_.empty()
                 ? 0.0
                 : static_cast<double>(
                       std::count_if(sample_distance_.begin(), sample_distance_.end(), close)) /
                       static_cast<double>(sample_distance_.size());
  m.fscore =
      m.precision + m.recall > 0 ? 2 * m.precision * m.recall / (m.precision + m.recall) : 0.0;
  return m;
}

}  // namespace nbv::planner

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "oracle/entity_labels.h"
#include "oracle/mesh_crop.h"
#include "oracle/rri_scorer.h"
#include "planner/capture.h"
#include "util/parameters.h"

namespace nbv::planner {

struct MetricsOptions {
  double fscore_threshold_m = 0.05;    // tau of precision, recall and F-score
  double recall_samples_per_m2 = 400;  // area-weighted surface samples of the region (5 cm apart)
  int max_recall_samples = 500000;     // bounds the samples of a very large region
  // The region: empty for the whole (decimated) GT mesh, else "xmin,ymin,zmin,xmax,ymax,zmax" (m,
  // world): faces whose box meets it, and only the reconstruction's points inside it.
  std::string box;

  bool Check(std::string* error) const;
  // The parsed box; nullopt for the whole mesh. Throws ConfigError naming planner.metrics.box.
  std::optional<Eigen::AlignedBox3d> Box() const;
};
void RegisterParameters(MetricsOptions* options, ParameterSet* parameters);  // planner.metrics.*

// The part of the GT mesh that every metric of an episode is measured against: fixed per episode
// and the same for every policy.
class EvaluationRegion {
 public:
  // Throws ConfigError when the region holds no face. `seed` draws the surface samples.
  EvaluationRegion(const geometry::TriangleMesh& mesh,
                   const MetricsOptions& options,
                   uint64_t seed);
  // An entity's region (a focus, docs/entities.md) instead of options.box: its mesh crop, and only
  // the points inside the oriented box.
  EvaluationRegion(const geometry::TriangleMesh& mesh,
                   const oracle::EntityRegion& region,
                   const MetricsOptions& options,
                   uint64_t seed);

  const oracle::CroppedMesh& crop() const { return crop_; }
  // Area-weighted uniform samples of the region's surface (the recall reference): of the crop's
  // faces, the parts inside the region.
  const std::vector<Eigen::Vector3f>& surface_samples() const { return samples_; }
  // The points inside the region with their faces (faces may be empty: unknown). Without a box
  // that is all of them, handed through without a copy.
  CapturedPoints Select(CapturedPoints points) const;

 private:
  void SampleRegionSurface(const MetricsOptions& options, uint64_t seed);

  std::optional<oracle::EntityRegion> box_;  // axis-aligned boxes have the identity pose
  oracle::CroppedMesh crop_;
  std::vector<Eigen::Vector3f> samples_;
};

// Reconstruction quality against a region. Accuracy, completeness and Chamfer are the oracle's
// (squared point-triangle distances, paper eqs. 22-24); precision is the share of points within
// tau of the region's mesh, recall the share of surface samples within tau of a point, and the
// F-score their harmonic mean (the Tanks and Temples benchmark's definitions).
struct ReconstructionMetrics {
  double accuracy = 0, completeness = 0, chamfer = 0;
  double precision = 0, recall = 0, fscore = 0;
  int64_t num_points = 0;  // points of the reconstruction inside the region
};

// The metrics of a reconstruction that grows, kept incrementally: Add() costs what scoring one
// candidate costs. Identical results for any thread count.
class ReconstructionEvaluator {
 public:
  // Throws ConfigError when no initial point lies inside the region.
  ReconstructionEvaluator(const EvaluationRegion& region,
                          const std::vector<Eigen::Vector3f>& initial_points,
                          const MetricsOptions& options,
                          int num_threads);
  ~ReconstructionEvaluator();

  void Add(CapturedPoints captured);
  ReconstructionMetrics metrics() const;
  // Scores a candidate capture against the current reconstruction (the oracle policy's RRI).
  const oracle::RriScorer& scorer() const { return *scorer_; }
  const EvaluationRegion& region() const { return region_; }

 private:
  void UpdateRecall(const std::vector<Eigen::Vector3f>& points);

  const EvaluationRegion& region_;
  double tau_squared_;
  int num_threads_;
  std::unique_ptr<oracle::RriScorer> scorer_;
  std::vector<double> sample_distance_;  // min(d(sample, R)^2, tau^2) per surface sample
};

}  // namespace nbv::planner

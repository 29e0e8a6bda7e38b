// SPDX-License-Identifier: Apache-2.0
#include "oracle/oracle_labeler.h"

#include <chrono>
#include <cmath>

#include "oracle/mesh_crop.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/parallel.h"

namespace nbv::oracle {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

bool AllFinite(const aria::Snippet& snippet) {
  for (const geometry::Rigid3d& pose : snippet.T_world_rig) {
    if (!pose.IsFinite()) return false;
  }
  for (const Eigen::Vector3f& p : snippet.points_world) {
    if (!p.allFinite()) return false;
  }
  return true;
}

}  // namespace

bool OracleOptions::Check(std::string* error) const {
  if (!candidates.Check(error) || !render.Check(error) || !entities.Check(error)) return false;
  return OptionsCheck("OracleOptions", error)
      .Require(crop_margin_m >= 0, "crop_margin_m", "crop_margin_m >= 0", crop_margin_m)
      .Require(num_threads >= 1, "num_threads", "num_threads >= 1", num_threads)
      .ok();
}

OracleLabeler::OracleLabeler(const geometry::TriangleMesh& mesh,
                             const geometry::CameraCalibration& rgb,
                             const OracleOptions& options,
                             std::vector<aria::Entity> entities)
    : mesh_(mesh),
      options_(options),
      camera_(CandidateCamera(rgb, options.render)),
      mesh_sha256_(geometry::ContentSha256(mesh)),
      entities_(std::move(entities)) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  // A named uid the scene lacks is refused here rather than at every snippet.
  if (options.entities.enabled())
    SelectEntities(entities_, Eigen::Vector3d::Zero(), options.entities);
  raycaster_ = std::make_unique<geometry::MeshRaycaster>(mesh_);
}

OracleLabeler::~OracleLabeler() = default;

const EnumNames<LabelStatus>& LabelStatusNames() {
  static const EnumNames<LabelStatus> kNames(
      "label status",
      {{LabelStatus::kOk, "ok"},
       {LabelStatus::kNoFrames, "no_frames"},
       {LabelStatus::kNonFiniteInput, "non_finite_input"},
       {LabelStatus::kNoSemidensePoints, "no_semidense_points"},
       {LabelStatus::kNoValidCandidates, "no_valid_candidates"},
       {LabelStatus::kEmptyCrop, "empty_crop"},
       {LabelStatus::kNoCandidatesGenerated, "no_candidates_generated"},
       {LabelStatus::kNoGtMesh, "no_gt_mesh"},
       {LabelStatus::kNoHits, "no_hits"},
       {LabelStatus::kNonFinite, "non_finite"}});
  return kNames;
}

std::string ToString(LabelStatus status) { return LabelStatusNames().Name(status); }

SnippetLabels OracleLabeler::Label(const aria::Snippet& snippet) const {
  return LabelImpl(snippet, nullptr);
}

SnippetLabels OracleLabeler::Label(const aria::Snippet& snippet,
                                   const CandidateSet& candidates) const {
  return LabelImpl(snippet, &candidates);
}

SnippetLabels OracleLabeler::LabelImpl(const aria::Snippet& snippet,
                                       const CandidateSet* candidates) const {
  const Clock::time_point start = Clock::now();
  SnippetLabels labels;
  labels.scene_id = snippet.scene_id;
  labels.snippet_index = snippet.index;
  labels.mesh_sha256 = mesh_sha256_;
  labels.num_semidense_points = static_cast<int>(snippet.num_points());
  auto invalid = [&](LabelStatus reason) {
    labels.valid = false;
    labels.reason = reason;
    labels.times.total_ms = MillisecondsSince(start);
    return labels;
  };
  if (snippet.T_world_rig.empty()) return invalid(LabelStatus::kNoFrames);
  if (!AllFinite(snippet)) return invalid(LabelStatus::kNonFiniteInput);
  if (snippet.points_world.empty()) return invalid(LabelStatus::kNoSemidensePoints);

  Clock::time_point stage = Clock::now();
  labels.candidate_set = candidates != nullptr
                             ? *candidates
                             : GenerateSnippetCandidates(snippet, *raycaster_, options_.candidates);
  labels.times.candidates_ms = MillisecondsSince(stage);
  if (labels.candidate_set.kept.empty()) return invalid(LabelStatus::kNoValidCandidates);

  stage = Clock::now();
  const std::vector<geometry::Rigid3d> poses = labels.candidate_set.KeptPoses();
  labels.renders =
      RenderCandidates(*raycaster_, camera_, poses, options_.render, options_.num_threads);
  labels.times.render_ms = MillisecondsSince(stage);

  // Scoring box: occupancy bounds, candidate points and semi-dense points (original
  // _compute_bounds).
  Eigen::AlignedBox3d box = snippet.occupancy_bounds;
  for (const Eigen::Vector3f& p : snippet.points_world) box.extend(p.cast<double>());
  for (const CandidateRender& render : labels.renders) {
    for (const Eigen::Vector3f& p : render.points_world) box.extend(p.cast<double>());
  }
  box.min().array() -= options_.crop_margin_m;
  box.max().array() += options_.crop_margin_m;
  labels.scoring_box = box;
  const CroppedMesh crop = CropMesh(mesh_, box);
  labels.crop_faces = static_cast<int>(crop.mesh.num_faces());
  if (crop.mesh.num_faces() == 0) return invalid(LabelStatus::kEmptyCrop);

  const RriScorer scorer(crop, snippet.points_world, options_.num_threads, raycaster_.get());
  labels.before = scorer.before();

  // Each direction in its own parallel pass over the candidates, so that both can be timed.
  const size_t count = poses.size();
  std::vector<double> accuracy_sums(count), completeness_sums(count);
  stage = Clock::now();
  ParallelFor(count, options_.num_threads, [&](size_t c) {
    accuracy_sums[c] =
        scorer.AccuracySum(labels.renders[c].points_world, &labels.renders[c].point_faces);
  });
  labels.times.point_to_mesh_ms = scorer.base_point_to_mesh_ms() + MillisecondsSince(stage);
  stage = Clock::now();
  ParallelFor(count, options_.num_threads, [&](size_t c) {
    completeness_sums[c] = scorer.CompletenessSum(labels.renders[c].points_world);
  });
  labels.times.mesh_to_points_ms = scorer.base_mesh_to_points_ms() + MillisecondsSince(stage);

  labels.candidates.resize(count);
  for (size_t c = 0; c < count; ++c) {
    CandidateLabel& label = labels.candidates[c];
    const CandidateRender& render = labels.renders[c];
    label.shell_index = labels.candidate_set.kept[c];
    label.T_world_cam = poses[c];
    label.num_points = static_cast<int>(render.points_world.size());
    label.hit_ratio = render.hit_ratio();
    label.after =
        scorer.Combine(render.points_world.size(), accuracy_sums[c], completeness_sums[c]);
    label.rri = RelativeReconstructionImprovement(labels.before.chamfer(), label.after.chamfer());
    label.valid = std::isfinite(label.rri) && label.num_points > 0;
    label.reason = label.num_points == 0      ? LabelStatus::kNoHits
                   : std::isfinite(label.rri) ? LabelStatus::kOk
                                              : LabelStatus::kNonFinite;
  }

  if (options_.entities.enabled()) {
    stage = Clock::now();
    labels.entities_labeled = true;
    std::vector<bool> candidate_valid(count);
    for (size_t c = 0; c < count; ++c) candidate_valid[c] = labels.candidates[c].valid;
    const Eigen::Vector3d rig_position = snippet.last_T_world_rig().translation;
    for (const aria::Entity* entity : SelectEntities(entities_, rig_position, options_.entities)) {
      const EntityRegion region = EntityRegion::Of(*entity, options_.entities.margin_m);
      EntityLabel label = LabelEntity(*entity,
                                      region,
                                      mesh_,
                                      *raycaster_,
                                      snippet.points_world,
                                      labels.renders,
                                      candidate_valid,
                                      options_.num_threads);
      label.distance_m = region.Distance(rig_position);
      labels.entities.push_back(std::move(label));
    }
    for (size_t c = 0; c < count; ++c) {
      labels.candidates[c].rri_total =
          TotalRri(labels.entities, c, labels.candidates[c].rri, options_.entities);
    }
    labels.times.entities_ms = MillisecondsSince(stage);
  }

  labels.valid = true;
  labels.reason = LabelStatus::kOk;
  labels.times.total_ms = MillisecondsSince(start);
  return labels;
}

}  // namespace nbv::oracle

// SPDX-License-Identifier: Apache-2.0
#include "guidance/guidance_eval.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "geometry/mesh_raycaster.h"
#include "mapping/point_rules.h"
#include "oracle/mesh_preparation.h"
#include "oracle/oracle_labeler.h"
#include "util/check.h"
#include "util/errors.h"
#include "vin/net/vin_scorer.h"

namespace nbv::guidance {

namespace {

bool Kept(oracle::RejectionReason reason) {
  return reason == oracle::RejectionReason::kNone || reason == oracle::RejectionReason::kOverCap;
}

}  // namespace

GuidanceEval EvaluateGuidance(const std::string& scene_dir,
                              const std::string& kind,
                              const GuideOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  const aria::AriaScene scene = aria::LoadAriaScene(scene_dir, options.labeler.scene);
  if (!scene.mesh_path) throw ParseError(scene_dir, "no GT mesh to grade guidance with");
  const aria::Snippetizer snippetizer(scene, options.labeler.snippets);
  const oracle::PreparedMesh mesh =
      oracle::PrepareMesh(*scene.mesh_path, options.labeler.mesh, scene.world_bound_m);
  const oracle::OracleLabeler labeler(mesh.mesh, scene.RgbCamera(), options.labeler.oracle);
  const geometry::MeshRaycaster raycaster(mesh.mesh);
  vin::VinScorer scorer(options.model_dir.empty() ? vin::DefaultModelDir() : options.model_dir,
                        options.features);
  const oracle::CandidateOptions& candidates = options.labeler.oracle.candidates;
  // Safety is the mesh's clearance and path rules on every draw: without the free-space rule,
  // which would name a draw outside the snippet's occupancy bounds and test nothing else (the
  // point rules' bounds also take the map's window, so they keep such draws).
  oracle::CandidateOptions safety = candidates;
  safety.ensure_free_space = false;
  mapping::PointMap map(candidates.points);

  GuidanceEval eval;
  eval.scene_id = scene.scene_id;
  eval.kind = kind;
  for (int i = 0; i < snippetizer.num_snippets(); ++i) {
    const aria::Snippet snippet = snippetizer.Make(i);
    ++eval.snippets;
    const oracle::CandidateSet by_mesh =
        oracle::GenerateSnippetCandidates(snippet, raycaster, candidates);
    const oracle::CandidateSet by_mesh_safety =
        oracle::GenerateSnippetCandidates(snippet, raycaster, safety);
    const oracle::CandidateSet by_points =
        mapping::GeneratePointPrunedCandidates(&map, snippet, candidates);
    NBV_CHECK(by_mesh.shell.size() == by_points.shell.size() &&
              by_mesh.shell.size() == by_mesh_safety.shell.size());
    const auto mesh_unsafe = [&](size_t d) {
      const oracle::RejectionReason reason = by_mesh_safety.shell[d].rejection;
      return reason == oracle::RejectionReason::kTooCloseToMesh ||
             reason == oracle::RejectionReason::kPathCollision;
    };
    for (size_t d = 0; d < by_mesh.shell.size(); ++d) {
      const oracle::RejectionReason mesh_reason = by_mesh.shell[d].rejection;
      const bool points_keep = Kept(by_points.shell[d].rejection);
      if (mesh_unsafe(d)) {
        ++eval.mesh_unsafe;
        eval.mesh_unsafe_rejected_by_points += !points_keep;
      } else if (Kept(mesh_reason)) {
        ++eval.mesh_kept;
        eval.mesh_kept_kept_by_points += points_keep;
        if (!points_keep)
          ++eval.mesh_kept_rejected_by[static_cast<size_t>(by_points.shell[d].rejection)];
      }
    }
    const Recommendation points_pick =
        ScoreAndRecommend(scorer, snippet, by_points, labeler.camera());
    const Recommendation mesh_pick = ScoreAndRecommend(scorer, snippet, by_mesh, labeler.camera());
    if (!points_pick.valid || !mesh_pick.valid) {
      eval.no_recommendation += !points_pick.valid;
      continue;
    }
    // The oracle's RRI of every mesh-kept candidate and of the mesh-free pick, in one labeling.
    // The pick may be a draw the mesh rules accept but that the mesh pipeline's cap left out (the
    // points rejected earlier draws): it is labeled too, and counts towards the best.
    oracle::CandidateSet graded = by_mesh;
    if (std::find(graded.kept.begin(), graded.kept.end(), points_pick.best.shell_index) ==
        graded.kept.end()) {
      graded.kept.push_back(points_pick.best.shell_index);
      std::sort(graded.kept.begin(), graded.kept.end());
    }
    const oracle::SnippetLabels labels = labeler.Label(snippet, graded);
    if (!labels.valid) continue;
    std::map<int, double> rri;
    double best = 0;
    for (const oracle::CandidateLabel& c : labels.candidates) {
      rri[c.shell_index] = c.valid ? c.rri : 0.0;
      if (Kept(by_mesh.shell[c.shell_index].rejection)) best = std::max(best, rri[c.shell_index]);
    }
    if (best <= 0) continue;
    ++eval.picks;
    const oracle::RejectionReason mesh_pick_by_points =
        by_points.shell[mesh_pick.best.shell_index].rejection;
    if (!Kept(mesh_pick_by_points))
      ++eval.mesh_pick_rejected_by[static_cast<size_t>(mesh_pick_by_points)];
    const bool unsafe = mesh_unsafe(static_cast<size_t>(points_pick.best.shell_index));
    eval.unsafe_picks += unsafe;
    eval.points_ratio_sum += unsafe ? 0.0 : rri.at(points_pick.best.shell_index) / best;
    eval.mesh_ratio_sum += rri.at(mesh_pick.best.shell_index) / best;
  }
  eval.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return eval;
}

}  // namespace nbv::guidance

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>

#include "guidance/guide.h"

namespace nbv::guidance {

// How mesh-free guidance compares with the mesh on one scene that has a GT mesh (docs/guidance.md,
// `nbv_guide eval`): the mesh only grades, the system never sees it. Snippets in order; each draws
// one shell, pruned by the mesh rules and by the point rules (the map of the snippets so far), and
// the kept candidates of both are labeled with the oracle RRI.
struct GuidanceEval {
  std::string scene_id, kind;
  int snippets = 0;
  // Pruning agreement over every draw: of the draws the mesh rejects as unsafe (too close to the
  // mesh, path collision; the mesh rules without the free-space rule, so that every draw is
  // tested), how many the points reject; of the mesh-kept draws (kept or over the cap), how many
  // the points keep.
  int mesh_unsafe = 0, mesh_unsafe_rejected_by_points = 0;
  int mesh_kept = 0, mesh_kept_kept_by_points = 0;
  // Where the mesh-free figures are lost, by the point rule that rejects: the mesh-kept draws the
  // points reject, and the picks of the mesh-pruned pipeline the points reject (of `picks`).
  using ReasonCounts = std::array<int, static_cast<size_t>(oracle::kLastRejectionReason) + 1>;
  ReasonCounts mesh_kept_rejected_by{}, mesh_pick_rejected_by{};
  // Picks (snippets where both pipelines recommend and the oracle's best over the mesh-kept
  // candidates is > 0): the oracle RRI of the mesh-free and of the mesh-pruned pipeline's pick,
  // each over that best (an unsafe mesh-free pick counts 0), summed; unsafe mesh-free picks.
  int picks = 0, unsafe_picks = 0, no_recommendation = 0;
  double points_ratio_sum = 0, mesh_ratio_sum = 0;
  double seconds = 0;
};

GuidanceEval EvaluateGuidance(const std::string& scene_dir,
                              const std::string& kind,
                              const GuideOptions& options);

}  // namespace nbv::guidance

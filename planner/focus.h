// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "aria/entities.h"
#include "aria/snippetizer.h"
#include "planner/reconstruction_metrics.h"

namespace nbv::planner {

// What an episode's views should reconstruct besides the scene (paper XIII.A, docs/entities.md):
// an entity, and its region as an evaluation region (its metrics, and the oracle's RRI_e).
struct Focus {
  aria::Entity entity;
  std::unique_ptr<EvaluationRegion> region;
};

// The entities a list of focus specs names at one start (docs/entities.md):
//   UID       the scene's object with that uid (an error when the scene has none);
//   CLASS     the scene's object of that class nearest the start's last rig position;
//   near:N    the N nearest objects of different classes;
//   box:...   a user's box, cx,cy,cz,sx,sy,sz[,yaw_deg[,class]] (aria::ParseEntityBox);
// plus every box of `user_boxes`. A named entity the start cannot focus on (its region holds no
// point of the start's P_t, or no mesh face) is left out with a line in `skipped`; near:N passes
// over such entities to the next nearest. Each entity once, in the order named.
std::vector<aria::Entity> ResolveFocus(const std::vector<std::string>& specs,
                                       const std::vector<aria::Entity>& scene_entities,
                                       const std::vector<aria::Entity>& user_boxes,
                                       const aria::Snippet& start,
                                       const geometry::TriangleMesh& mesh,
                                       double margin_m,
                                       double world_bound_m,
                                       std::vector<std::string>* skipped);

// The focus on `entity`: its region grown by margin_m, with the region's surface samples drawn
// from `seed`. Throws ConfigError when the region holds no mesh face.
Focus MakeFocus(const aria::Entity& entity,
                const geometry::TriangleMesh& mesh,
                double margin_m,
                const MetricsOptions& options,
                uint64_t seed);

// "uid 12 (chair)", "box -1", as reports name a focus.
std::string FocusName(const aria::Entity& entity);

}  // namespace nbv::planner

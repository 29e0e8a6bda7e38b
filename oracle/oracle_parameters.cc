// SPDX-License-Identifier: Apache-2.0
#include "oracle/oracle_parameters.h"

#include <cmath>

#include "util/options_check.h"
#include "util/sha256.h"

namespace nbv::oracle {

bool LabelerOptions::Check(std::string* error) const {
  if (!oracle.Check(error) || !mesh.Check(error) || !snippets.Check(error)) return false;
  return OptionsCheck("LabelerOptions", error)
      .Require(std::isfinite(scene.world_bound_m) && scene.world_bound_m > 0,
               "scene.world_bound_m",
               "finite, > 0",
               scene.world_bound_m)
      .ok();
}

void RegisterParameters(OracleOptions* oracle, MeshOptions* mesh, ParameterSet* p) {
  p->Add(
      "mesh.decimate", &mesh->decimate, "quadric decimation before everything else (original: on)");
  p->Add("mesh.keep_ratio", &mesh->keep_ratio, "fraction of edges kept by decimation, (0, 1]");
  p->Add("mesh.cache_dir",
         &mesh->cache_dir,
         "decimated mesh cache; empty: $NBV_CACHE_DIR or ~/.cache/nbv");

  CandidateOptions* c = &oracle->candidates;
  p->Add("candidates.num_candidates", &c->num_candidates, "N_q, candidates kept per snippet");
  p->Add("candidates.oversample_factor", &c->oversample_factor, "shell draws = ceil(N_q * factor)");
  p->Add("candidates.min_radius_m", &c->min_radius_m, "r_min, m");
  p->Add("candidates.max_radius_m", &c->max_radius_m, "r_max, m");
  p->Add("candidates.min_elevation_deg", &c->min_elevation_deg, "theta_min, deg");
  p->Add("candidates.max_elevation_deg", &c->max_elevation_deg, "theta_max, deg");
  p->Add("candidates.azimuth_span_deg", &c->azimuth_span_deg, "psi_span (total), deg");
  p->AddEnum(
      "candidates.sampling", &c->sampling, SamplingStrategyNames(), "direction distribution");
  p->Add("candidates.kappa", &c->kappa, "Power Spherical concentration");
  p->Add("candidates.align_to_gravity",
         &c->align_to_gravity,
         "sample in the gravity-aligned reference frame");
  p->AddEnum(
      "candidates.view_mode", &c->view_mode, ViewDirectionModeNames(), "base view direction");
  p->Add("candidates.target_point_world.x",
         &c->target_point_world.x(),
         "target_point mode: world x, m");
  p->Add("candidates.target_point_world.y",
         &c->target_point_world.y(),
         "target_point mode: world y, m");
  p->Add("candidates.target_point_world.z",
         &c->target_point_world.z(),
         "target_point mode: world z, m");
  p->Add("candidates.yaw_jitter_deg",
         &c->yaw_jitter_deg,
         "yaw ~ U(-v, v), deg (paper eq. 16 reads v/2)");
  p->Add("candidates.pitch_jitter_deg", &c->pitch_jitter_deg, "pitch ~ U(-v, v), deg");
  p->Add("candidates.roll_jitter_deg", &c->roll_jitter_deg, "roll ~ U(-v, v), deg");
  p->Add("candidates.ensure_free_space",
         &c->ensure_free_space,
         "reject centres outside the occupancy bounds");
  p->Add("candidates.min_distance_to_mesh_m",
         &c->min_distance_to_mesh_m,
         "reject centres this close to the mesh, m");
  p->Add("candidates.ensure_collision_free",
         &c->ensure_collision_free,
         "reject blocked straight paths");
  p->Add("candidates.path_samples", &c->path_samples, "samples on the path, both ends included");
  p->Add("candidates.path_clearance_m", &c->path_clearance_m, "clearance of every path sample, m");
  p->AddEnum("candidates.pruning",
             &c->pruning,
             CandidatePruningNames(),
             "prune against the GT mesh or the device's own point map (auto: the mesh when the "
             "scene has one)");
  PointPruningOptions* points = &c->points;
  p->Add("candidates.points.map_resolution_m", &points->map_resolution_m, "octree leaf edge, m");
  p->Add("candidates.points.map_max_range_m",
         &points->map_max_range_m,
         "rays from the observing camera carve free space up to this length, m");
  p->Add("candidates.points.window_s",
         &points->window_s,
         "point queries use the points of the snippets ending this many recording seconds before "
         "the newest (and the newest)");
  p->Add("candidates.points.recall_radius_m",
         &points->recall_radius_m,
         "the point queries also see the recording's earlier points within this of the newest "
         "camera, one per 5 cm voxel (0: the window's only), m");
  p->Add("candidates.points.floor_margin_m",
         &points->floor_margin_m,
         "centres this far above the floor and below the ceiling, m");
  p->Add("candidates.points.path_margin_m",
         &points->path_margin_m,
         "within this of the rig's own path counts as free space, m");
  p->Add("candidates.points.min_clearance_m",
         &points->min_clearance_m,
         "no point or occupied voxel this close to the centre, m");
  p->Add("candidates.points.path_clearance_m",
         &points->path_clearance_m,
         "no point this close to the straight path from the rig, m");
  p->Add("candidates.points.min_view_distance_m",
         &points->min_view_distance_m,
         "no point in the view cone closer than this, m");
  p->Add("candidates.points.view_cone_half_angle_deg",
         &points->view_cone_half_angle_deg,
         "half angle of that cone about the optical axis, deg");
  p->Add("candidates.seed", &c->seed, "base seed of the candidate shells");
  p->AddEnum(
      "candidates.seed_mode",
      &c->seed_mode,
      SeedModeNames(),
      "per_snippet: seed from (seed, scene, snippet); shared_shell: one shell for all (original)");

  RenderOptions* r = &oracle->render;
  p->AddEnum("render.camera_model",
             &r->camera_model,
             CandidateCameraModelNames(),
             "candidate camera: pinhole (original, distortion dropped) or fisheye624 (exact)");
  p->Add("render.template_width_px",
         &r->template_width_px,
         "RGB calibration first rescaled to this width, px");
  p->Add("render.resolution_scale", &r->resolution_scale, "then scaled by this (0.5: 120 x 120)");
  p->Add("render.z_near_m", &r->z_near_m, "valid depth > z_near, m");
  p->Add("render.z_far_m", &r->z_far_m, "valid depth < z_far, m");
  p->Add(
      "render.cull_backfaces", &r->cull_backfaces, "skip back faces (the original renders them)");
  p->Add("render.backprojection_stride",
         &r->backprojection_stride,
         "keep every n-th pixel per direction");

  p->Add("scoring.crop_margin_m",
         &oracle->crop_margin_m,
         "margin added to the scoring box before cropping, m");

  EntityOptions* e = &oracle->entities;
  p->Add(
      "entities.max_per_snippet",
      &e->max_per_snippet,
      "label RRI_e for up to this many entities near the last rig pose, nearest first (0 and none "
      "named: no entity labels)");
  p->Add("entities.radius_m", &e->radius_m, "entities whose region comes this close, m");
  p->Add("entities.uids", &e->uids, "comma-separated object uids always labeled");
  p->Add("entities.classes", &e->classes, "comma-separated class names always labeled");
  p->Add("entities.margin_m", &e->margin_m, "the entity's box grows by this on every side, m");
  p->Add("entities.entity_weight", &e->entity_weight, "eq. 51: weight of each RRI_e in rri_total");
  p->Add(
      "entities.scene_weight", &e->scene_weight, "eq. 51: lambda_scene, weight of the scene RRI");
  p->Add("num_threads", &oracle->num_threads, "worker threads; labels are identical for any value");
}

}  // namespace nbv::oracle

namespace nbv::oracle {

void RegisterParameters(LabelerOptions* options, ParameterSet* parameters) {
  RegisterParameters(&options->oracle, &options->mesh, parameters);
  aria::RegisterParameters("snippets", &options->snippets, parameters);
  aria::RegisterParameters(&options->scene, parameters);
}

std::string LabelerConfigSignature(const ParameterSet& parameters) {
  std::string text;
  for (const auto& [key, value] : parameters.Values()) {
    const bool labeler = key.rfind("mesh.", 0) == 0 || key.rfind("candidates.", 0) == 0 ||
                         key.rfind("render.", 0) == 0 || key.rfind("scoring.", 0) == 0 ||
                         key.rfind("snippets.", 0) == 0 || key.rfind("entities.", 0) == 0;
    if (labeler && key != "mesh.cache_dir") text += key + "=" + value + "\n";
  }
  return Sha256Hex(text);
}

}  // namespace nbv::oracle

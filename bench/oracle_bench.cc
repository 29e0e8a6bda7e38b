// SPDX-License-Identifier: Apache-2.0
// nbv_bench_oracle: per-stage oracle labeling times on a synthetic scene, for 1 and 2 threads, and
// the speed-up over the brute-force Chamfer reference on the same snippet.
//
//   build/bin/nbv_bench_oracle [--scene DIR] [--snippets N] [--keep-ratio R] [--scale-check]
//                              [--entities N]
//
// Without an existing --scene it generates a default synthetic scene with 3x denser SLAM points (so
// that snippets carry >= 20k semi-dense points, like real ASE snippets), into --scene or a
// temporary directory.
#include <embree3/rtcore.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <unordered_map>

#include "aria/entities.h"
#include "aria/scene.h"
#include "bench/proc_status.h"
#include "oracle/depth_renderer.h"
#include "oracle/mesh_crop.h"
#include "oracle/mesh_preparation.h"
#include "oracle/oracle_labeler.h"
#include "scene_gen/scene_generator.h"
#include "util/errors.h"

namespace {

using namespace nbv;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The render stage's floor: Embree itself (the bench talks to it directly, unlike the product,
// which keeps it behind geometry::MeshRaycaster) casting the same pixel-centre rays of every
// candidate in coherent packets of 16 on one thread, with the scene built as the raycaster builds
// it and nothing done with the hits. Returns milliseconds per snippet of `poses`.
double RawEmbreeMs(const geometry::TriangleMesh& mesh,
                   const geometry::CameraModel& camera,
                   const std::vector<std::vector<geometry::Rigid3d>>& poses_per_snippet) {
  RTCDevice device = rtcNewDevice("threads=1");
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  float* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry,
                                                                RTC_BUFFER_TYPE_VERTEX,
                                                                0,
                                                                RTC_FORMAT_FLOAT3,
                                                                4 * sizeof(float),
                                                                mesh.num_vertices()));
  for (size_t i = 0; i < mesh.num_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) vertices[4 * i + k] = mesh.vertices[i][k];
    vertices[4 * i + 3] = 0;
  }
  rtcSetSharedGeometryBuffer(geometry,
                             RTC_BUFFER_TYPE_INDEX,
                             0,
                             RTC_FORMAT_UINT3,
                             mesh.faces.data(),
                             0,
                             3 * sizeof(uint32_t),
                             mesh.num_faces());
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  const std::vector<Eigen::Vector3d> rays = oracle::RenderedRays(camera).directions;
  double total_ms = 0;
  size_t hits = 0;
  for (const std::vector<geometry::Rigid3d>& poses : poses_per_snippet) {
    std::vector<Eigen::Vector3f> directions;
    for (const geometry::Rigid3d& pose : poses) {
      for (const Eigen::Vector3d& ray : rays)
        directions.push_back((pose.rotation * ray).cast<float>());
    }
    const auto start = Clock::now();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (size_t c = 0; c < poses.size(); ++c) {
      const Eigen::Vector3f origin = poses[c].translation.cast<float>();
      for (size_t first = 0; first < rays.size(); first += 16) {
        alignas(64) RTCRayHit16 packet;
        alignas(64) int valid[16];
        for (size_t k = 0; k < 16; ++k) {
          const size_t i = std::min(first + k, rays.size() - 1);
          const Eigen::Vector3f& d = directions[c * rays.size() + i];
          valid[k] = first + k < rays.size() ? -1 : 0;
          packet.ray.org_x[k] = origin.x();
          packet.ray.org_y[k] = origin.y();
          packet.ray.org_z[k] = origin.z();
          packet.ray.dir_x[k] = d.x();
          packet.ray.dir_y[k] = d.y();
          packet.ray.dir_z[k] = d.z();
          packet.ray.tnear[k] = 0;
          packet.ray.tfar[k] = std::numeric_limits<float>::infinity();
          packet.ray.mask[k] = 0xFFFFFFFFu;
          packet.ray.flags[k] = 0;
          packet.ray.time[k] = 0;
          packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &context, &packet);
        for (size_t k = 0; k < 16; ++k)
          hits += valid[k] && packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      }
    }
    total_ms += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  }
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  std::printf("raw Embree: %zu hits\n", hits);
  return total_ms / std::max<size_t>(1, poses_per_snippet.size());
}

// Peak resident set size (VmHWM) of this process in MB, and a reset of it to the current size
// (Linux: writing 5 to clear_refs), so that each stage of the scale check reports its own peak.
double PeakRssMb() { return bench::ProcStatusMb("/proc/self/status", "VmHWM"); }
void ResetPeakRss() { std::ofstream("/proc/self/clear_refs") << "5"; }

// Each face split in four at its edge midpoints (shared midpoints stay shared), until the mesh has
// at least `min_faces`: an undecimated mesh of a real scan's size from a synthetic scene.
geometry::TriangleMesh Subdivided(geometry::TriangleMesh mesh, size_t min_faces) {
  while (mesh.num_faces() < min_faces) {
    geometry::TriangleMesh finer;
    finer.vertices = mesh.vertices;
    std::unordered_map<uint64_t, uint32_t> midpoints;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      const auto [it, added] = midpoints.emplace(key, finer.vertices.size());
      if (added) finer.vertices.push_back(0.5f * (mesh.vertices[a] + mesh.vertices[b]));
      return it->second;
    };
    for (const auto& f : mesh.faces) {
      const uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]),
                     ca = midpoint(f[2], f[0]);
      finer.faces.push_back({f[0], ab, ca});
      finer.faces.push_back({ab, f[1], bc});
      finer.faces.push_back({ca, bc, f[2]});
      finer.faces.push_back({ab, bc, ca});
    }
    mesh = std::move(finer);
  }
  return mesh;
}

// `snippet` with its points repeated, each copy moved by 1 cm Gaussian noise and given a new uid,
// until it has at least `min_points`: real-scan density (ASE snippets reach 100k points).
aria::Snippet Densified(const aria::Snippet& snippet, size_t min_points) {
  aria::Snippet dense = snippet;
  std::mt19937_64 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  uint64_t next_uid = snippet.point_uids.empty() ? 1 : snippet.point_uids.back() + 1;
  while (dense.num_points() < min_points && snippet.num_points() > 0) {
    for (size_t i = 0; i < snippet.num_points() && dense.num_points() < min_points; ++i) {
      dense.point_uids.push_back(next_uid++);
      dense.points_world.push_back(snippet.points_world[i] +
                                   Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
      dense.inv_dist_std.push_back(snippet.inv_dist_std[i]);
      dense.dist_std.push_back(snippet.dist_std[i]);
      dense.num_observations.push_back(snippet.num_observations[i]);
    }
  }
  for (const Eigen::Vector3f& p : dense.points_world)
    dense.occupancy_bounds.extend(p.cast<double>());
  return dense;
}

// The scale check: the scene's undecimated mesh subdivided to 1M+ faces and its densest snippet's
// points repeated to 100k, labeled on two threads; time and peak RSS per stage.
void ScaleCheck(const aria::AriaScene& scene,
                const std::string& cache_dir,
                const std::vector<aria::Snippet>& snippets) {
  ResetPeakRss();
  auto start = Clock::now();
  oracle::MeshOptions mesh_options;
  mesh_options.decimate = false;
  mesh_options.cache_dir = cache_dir;
  geometry::TriangleMesh mesh = oracle::PrepareMesh(*scene.mesh_path, mesh_options).mesh;
  const size_t undecimated_faces = mesh.num_faces();
  mesh = Subdivided(std::move(mesh), 1000000);
  const double mesh_s = Seconds(start), mesh_mb = PeakRssMb();
  if (snippets.empty()) throw ConfigError(scene.scene_id + ": no snippet for the scale check");
  const aria::Snippet* densest = &snippets.front();
  for (const aria::Snippet& s : snippets)
    if (s.num_points() > densest->num_points()) densest = &s;
  const aria::Snippet snippet = Densified(*densest, 100000);

  ResetPeakRss();
  start = Clock::now();
  oracle::OracleOptions options;
  options.num_threads = 2;
  const oracle::OracleLabeler labeler(mesh, scene.cameras[0], options);
  const double setup_s = Seconds(start), setup_mb = PeakRssMb();
  ResetPeakRss();
  const oracle::SnippetLabels labels = labeler.Label(snippet);
  const double label_mb = PeakRssMb();
  std::printf(
      "scale check (2 threads): %zu mesh faces (the undecimated %zu subdivided), snippet %d with "
      "%zu points (%zu repeated with 1 cm noise), %zu candidates, %d cropped faces\n",
      mesh.num_faces(),
      undecimated_faces,
      densest->index,
      snippet.num_points(),
      densest->num_points(),
      labels.candidates.size(),
      labels.crop_faces);
  std::printf("%-34s %10s %12s\n", "stage", "ms", "peak RSS MB");
  std::printf("%-34s %10.0f %12.0f\n", "read + subdivide mesh", 1000 * mesh_s, mesh_mb);
  std::printf("%-34s %10.0f %12.0f\n", "labeler set-up (Embree BVH)", 1000 * setup_s, setup_mb);
  std::printf("%-34s %10.0f %12s\n", "label: candidates", labels.times.candidates_ms, "");
  std::printf("%-34s %10.0f %12s\n", "label: render + backproject", labels.times.render_ms, "");
  std::printf("%-34s %10.0f %12s\n", "label: points -> mesh", labels.times.point_to_mesh_ms, "");
  std::printf("%-34s %10.0f %12s\n", "label: mesh -> points", labels.times.mesh_to_points_ms, "");
  std::printf("%-34s %10.0f %12.0f\n", "label: total", labels.times.total_ms, label_mb);
}

// What entity labels add to a snippet's labeling (2 threads): the labeler with up to `max_entities`
// entities per snippet (the nearest, whatever their distance) against the same snippets without,
// and each entity of the scene near a snippet labeled alone, by class (crops differ in size).
void EntityCost(const aria::AriaScene& scene,
                const std::string& scene_dir,
                const geometry::TriangleMesh& mesh,
                const std::vector<aria::Snippet>& snippets,
                int max_entities) {
  const std::vector<aria::Entity> entities = aria::ReadEntities(scene_dir, scene.world_bound_m);
  if (entities.empty()) throw ConfigError(scene_dir + ": no entity (object files) to label");
  oracle::OracleOptions options;
  options.num_threads = 2;
  const oracle::OracleLabeler scene_only(mesh, scene.cameras[0], options);
  options.entities.max_per_snippet = max_entities;
  options.entities.radius_m = 1e3;
  const oracle::OracleLabeler with_entities(mesh, scene.cameras[0], options, entities);
  struct ClassCost {
    int count = 0, labeled = 0;
    double ms = 0, faces = 0, share = 0;
  };
  std::map<std::string, ClassCost> by_class;
  const geometry::MeshRaycaster raycaster(mesh);
  double scene_ms = 0, entities_ms = 0, labeled = 0;
  for (const aria::Snippet& snippet : snippets) {
    const oracle::SnippetLabels labels = scene_only.Label(snippet);
    if (!labels.valid) continue;
    scene_ms += labels.times.total_ms;
    const oracle::SnippetLabels entity_labels = with_entities.Label(snippet);
    entities_ms += entity_labels.times.entities_ms;
    labeled += static_cast<double>(entity_labels.entities.size());
    std::vector<bool> valid;
    for (const oracle::CandidateLabel& candidate : labels.candidates)
      valid.push_back(candidate.valid);
    const Eigen::Vector3d rig = snippet.last_T_world_rig().translation;
    for (const aria::Entity& entity : entities) {
      const oracle::EntityRegion region =
          oracle::EntityRegion::Of(entity, options.entities.margin_m);
      if (region.Distance(rig) > 3.0) continue;
      const auto start = Clock::now();
      const oracle::EntityLabel label = oracle::LabelEntity(
          entity, region, mesh, raycaster, snippet.points_world, labels.renders, valid, 2);
      ClassCost& cost = by_class[entity.class_name.empty() ? "(unnamed)" : entity.class_name];
      const double ms = 1000 * Seconds(start);
      ++cost.count;
      cost.labeled += label.status == oracle::EntityLabelStatus::kOk ? 1 : 0;
      cost.ms += ms;
      cost.faces += label.crop_faces;
      cost.share += ms / labels.times.total_ms;
    }
  }
  const double n = static_cast<double>(snippets.size());
  std::printf(
      "entities (2 threads, up to %d per snippet, nearest first): scene labels %.1f ms per "
      "snippet, "
      "entity labels +%.1f ms for %.1f entities = +%.1f ms (%.1f %%) per entity\n",
      max_entities,
      scene_ms / n,
      entities_ms / n,
      labeled / n,
      entities_ms / std::max(labeled, 1.0),
      100 * (entities_ms / std::max(labeled, 1.0)) / (scene_ms / n));
  std::printf("%-16s %8s %8s %10s %12s %14s\n",
              "class (<= 3 m)",
              "labels",
              "ok",
              "crop faces",
              "ms/entity",
              "% of snippet");
  for (const auto& [name, cost] : by_class) {
    std::printf("%-16s %8d %8d %10.0f %12.2f %14.1f\n",
                name.c_str(),
                cost.count,
                cost.labeled,
                cost.faces / cost.count,
                cost.ms / cost.count,
                100 * cost.share / cost.count);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Benchmark of the oracle labeler: per-stage times and speed-up over brute force."};
  std::string scene_dir;
  int snippets = 6;
  double keep_ratio = 0.45;
  app.add_option(
      "--scene", scene_dir, "Scene directory; generated there (and kept) if it does not exist");
  app.add_option("--snippets", snippets, "Snippets to label per thread count")
      ->capture_default_str();
  app.add_option("--keep-ratio", keep_ratio, "Decimation keep ratio (1 = no decimation)")
      ->capture_default_str();
  bool skip_brute_force = false;
  app.add_flag(
      "--no-brute-force", skip_brute_force, "Skip the (minutes long) brute-force comparison");
  bool scale_check = false;
  app.add_flag("--scale-check",
               scale_check,
               "Also label a 100k-point snippet on the undecimated mesh subdivided to 1M+ faces "
               "(time and peak RSS per stage)");
  int entities = 0;
  app.add_option("--entities",
                 entities,
                 "Also time entity labels (RRI_e) for up to N entities per snippet, and per class")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string temporary =
        std::filesystem::temp_directory_path() / ("nbv_bench_" + std::to_string(::getpid()));
    if (scene_dir.empty() || !std::filesystem::exists(scene_dir)) {
      scene_gen::SceneGeneratorOptions options;
      options.layout.floor_plan.num_rooms = 4;
      options.walk.duration_s = 20;
      options.slam.furniture_density_per_m2 *= 3;
      options.slam.clutter_density_per_m2 *= 3;
      options.slam.wall_density_per_m2 *= 3;
      options.slam.floor_density_per_m2 *= 3;
      options.slam.max_observations_per_image *= 3;
      std::filesystem::create_directories(temporary);
      if (scene_dir.empty()) scene_dir = temporary + "/bench";
      std::cerr << "[bench] generating a synthetic scene into " << scene_dir << "\n";
      scene_gen::GenerateScene(options, 3, scene_dir);
    }
    const aria::AriaScene scene = aria::LoadAriaScene(scene_dir);
    const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
    oracle::MeshOptions mesh_options;
    mesh_options.decimate = keep_ratio < 1.0;
    mesh_options.keep_ratio = keep_ratio;
    mesh_options.cache_dir = temporary + "/cache";
    const oracle::PreparedMesh prepared = oracle::PrepareMesh(*scene.mesh_path, mesh_options);
    std::printf("scene %s: %zu mesh faces after decimation (keep %.2f), %d snippets\n",
                scene.scene_id.c_str(),
                prepared.mesh.num_faces(),
                keep_ratio,
                snippetizer.num_snippets());
    const int count = std::min(snippets, snippetizer.num_snippets());
    const int stride = std::max(1, snippetizer.num_snippets() / std::max(count, 1));
    std::vector<aria::Snippet> selected;
    for (int i = 0; i < count; ++i) selected.push_back(snippetizer.Make(i * stride));

    std::printf("%-8s %8s %8s %8s %10s %10s %10s %10s %10s %8s\n",
                "threads",
                "points",
                "faces",
                "cands",
                "candid_ms",
                "render_ms",
                "pt2mesh_ms",
                "mesh2pt_ms",
                "total_ms",
                "rate/s");
    oracle::SnippetLabels probe;
    std::vector<std::vector<geometry::Rigid3d>> poses_per_snippet;
    double render_ms_one_thread = 0;
    for (const int threads : {1, 2}) {
      oracle::OracleOptions options;
      options.num_threads = threads;
      const oracle::OracleLabeler labeler(prepared.mesh, scene.cameras[0], options);
      oracle::StageTimes sum;
      double points = 0, faces = 0, candidates = 0;
      const auto start = Clock::now();
      for (const aria::Snippet& snippet : selected) {
        const oracle::SnippetLabels labels = labeler.Label(snippet);
        sum.candidates_ms += labels.times.candidates_ms;
        sum.render_ms += labels.times.render_ms;
        sum.point_to_mesh_ms += labels.times.point_to_mesh_ms;
        sum.mesh_to_points_ms += labels.times.mesh_to_points_ms;
        sum.total_ms += labels.times.total_ms;
        points += labels.num_semidense_points;
        faces += labels.crop_faces;
        candidates += labels.candidates.size();
        if (threads == 1) {
          if (labels.crop_faces > probe.crop_faces) probe = labels;
          poses_per_snippet.emplace_back();
          for (const oracle::CandidateLabel& candidate : labels.candidates)
            poses_per_snippet.back().push_back(candidate.T_world_cam);
          render_ms_one_thread += labels.times.render_ms;
        }
      }
      const double n = static_cast<double>(selected.size());
      std::printf("%-8d %8.0f %8.0f %8.1f %10.1f %10.1f %10.1f %10.1f %10.1f %8.2f\n",
                  threads,
                  points / n,
                  faces / n,
                  candidates / n,
                  sum.candidates_ms / n,
                  sum.render_ms / n,
                  sum.point_to_mesh_ms / n,
                  sum.mesh_to_points_ms / n,
                  sum.total_ms / n,
                  n / Seconds(start));
    }

    const double raw_ms =
        RawEmbreeMs(prepared.mesh,
                    oracle::CandidateCamera(scene.cameras[0], oracle::RenderOptions{}),
                    poses_per_snippet);
    render_ms_one_thread /= std::max<size_t>(1, poses_per_snippet.size());
    std::printf(
        "render stage on 1 thread %.1f ms per snippet; raw Embree packet traversal of the "
        "same rays %.1f ms: %.2fx\n",
        render_ms_one_thread,
        raw_ms,
        render_ms_one_thread / raw_ms);

    // Brute force on the largest snippet: CD before plus one candidate, scaled to all candidates.
    for (const aria::Snippet& s : selected) {
      if (!skip_brute_force && s.index == probe.snippet_index) {
        const oracle::CroppedMesh crop = oracle::CropMesh(prepared.mesh, probe.scoring_box);
        auto start = Clock::now();
        const oracle::ChamferTerms before = oracle::BruteForceChamfer(s.points_world, crop.mesh);
        const double before_s = Seconds(start);
        std::vector<Eigen::Vector3f> fused = s.points_world;
        fused.insert(fused.end(),
                     probe.renders[0].points_world.begin(),
                     probe.renders[0].points_world.end());
        start = Clock::now();
        oracle::BruteForceChamfer(fused, crop.mesh);
        const double candidate_s = Seconds(start);
        const double brute_s = before_s + candidate_s * probe.candidates.size();
        std::printf(
            "brute force, snippet %d (%zu points, %zu faces, %zu candidates): before %.1f s + %.1f "
            "s per "
            "candidate = %.0f s single-threaded; labeler %.3f s on 1 thread: %.0fx faster\n",
            s.index,
            s.points_world.size(),
            crop.mesh.num_faces(),
            probe.candidates.size(),
            before_s,
            candidate_s,
            brute_s,
            probe.times.total_ms / 1000,
            brute_s / (probe.times.total_ms / 1000));
        std::printf("check: labeler CD before %.9g, brute force %.9g\n",
                    probe.before.chamfer(),
                    before.chamfer());
      }
    }
    if (entities > 0) EntityCost(scene, scene_dir, prepared.mesh, selected, entities);
    if (scale_check) ScaleCheck(scene, temporary + "/cache", selected);
    std::filesystem::remove_all(temporary);
  } catch (const std::exception& error) {
    std::cerr << "nbv_bench_oracle: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}

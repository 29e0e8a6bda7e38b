// SPDX-License-Identifier: Apache-2.0
// nbv_scene: inspect an Aria scene (ASE or MPS layout) and its 2 s snippets.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "aria/mps_export.h"
#include "aria/scene_info.h"
#include "geometry/point_cloud_io/point_cloud_io.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/parameter_cli.h"
#include "viz/top_view.h"

namespace {

// Plan view of the scene: mesh, semi-dense points (all, or one snippet's), walk and snippet
// cameras.
void WriteTopView(const nbv::aria::AriaScene& scene,
                  const nbv::aria::Snippetizer& snippetizer,
                  const std::vector<nbv::aria::Entity>& entities,
                  int snippet_index,
                  const std::string& out) {
  Eigen::AlignedBox2d bounds;
  std::vector<Eigen::Vector3d> path;
  for (const auto& pose : scene.trajectory.poses) {
    path.push_back(pose.T_world_device.translation);
    bounds.extend(Eigen::Vector2d(path.back().x(), path.back().y()));
  }
  nbv::geometry::TriangleMesh mesh;
  if (scene.mesh_path) {
    mesh = nbv::geometry::ReadPly(*scene.mesh_path, nullptr, scene.world_bound_m);
    const Eigen::AlignedBox3f box = mesh.Bounds();
    bounds.extend(Eigen::Vector2d(box.min().x(), box.min().y()));
    bounds.extend(Eigen::Vector2d(box.max().x(), box.max().y()));
  }
  nbv::viz::TopView view(bounds, 80.0);
  view.DrawMesh(mesh);
  std::vector<Eigen::Vector3f> points;
  if (snippet_index >= 0) {
    const nbv::aria::Snippet snippet = snippetizer.Make(snippet_index);
    points = snippet.points_world;
    view.DrawPoints(points, 0.0, 2.5, 2);
    view.DrawPath(path, {200, 200, 200}, 1);
    for (const auto& pose : snippet.T_world_rig) view.DrawCamera(pose, {220, 30, 30}, 0.3);
    view.DrawText("scene " + scene.scene_id + ", snippet " + std::to_string(snippet_index) + ": " +
                      std::to_string(points.size()) + " points",
                  0);
  } else {
    for (const auto& point : scene.points) points.push_back(point.p_world.cast<float>());
    view.DrawPoints(points, 0.0, 2.5, 1);
    view.DrawPath(path, {220, 30, 30}, 2);
    view.DrawText("scene " + scene.scene_id + ": " + std::to_string(points.size()) + " points, " +
                      std::to_string(scene.trajectory.poses.size()) + " poses",
                  0);
  }
  // Each entity's footprint over the rest: the bottom face of its oriented box (corners 0, 1, 3,
  // 2 of WorldCorners), closed.
  for (const nbv::aria::Entity& entity : entities) {
    const std::vector<Eigen::Vector3d> corners = entity.WorldCorners();
    view.DrawPath({corners[0], corners[1], corners[3], corners[2], corners[0]}, {230, 140, 20}, 2);
  }
  view.Save(out);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nbv::aria;
  CLI::App app{"Inspect an Aria scene directory (ASE or MPS layout) and its 2 s snippets."};
  app.require_subcommand(1);
  std::string directory, mesh, out;
  int index = 0;
  CLI::App* info = app.add_subcommand("info", "Print a JSON summary of the scene");
  info->add_option("DIR", directory, "Scene directory")->required();
  info->add_option("--mesh", mesh, "GT mesh PLY (default: scene_ply_<id>.ply in DIR)");
  CLI::App* snippet =
      app.add_subcommand("snippet", "Write one snippet's points P_t as a PLY or PCD point cloud");
  snippet->add_option("DIR", directory, "Scene directory")->required();
  snippet->add_option("--index", index, "Snippet index")->required();
  snippet->add_option("--out", out, "Output path, .ply or .pcd (binary, for PCL tools)")
      ->required();
  CLI::App* topview =
      app.add_subcommand("topview", "Draw a plan view PNG: mesh, points, walk (or one snippet)");
  topview->add_option("DIR", directory, "Scene directory")->required();
  topview->add_option("--out", out, "Output PNG path")->required();
  topview->add_option("--snippet", index, "Draw only this snippet's points and cameras");
  topview->add_option("--mesh", mesh, "GT mesh PLY (default: scene_ply_<id>.ply in DIR)");
  CLI::App* export_mps = app.add_subcommand(
      "export-mps",
      "Write the scene as an Aria MPS SLAM folder (OUT/slam/: 1 kHz closed-loop trajectory, "
      "semidense points and observations, online calibration), without its mesh, as a real "
      "recording has none");
  std::string mesh_out;
  export_mps->add_option("DIR", directory, "Scene directory")->required();
  export_mps->add_option("--out", out, "Output recording directory")->required();
  export_mps->add_option(
      "--mesh-out", mesh_out, "Also copy the scene's GT mesh here (kept apart: only for grading)");
  // The snippet options, filters included (docs/file_formats.md), for every subcommand.
  SnippetOptions snippet_options;
  nbv::ParameterSet parameters;
  RegisterParameters("snippets", &snippet_options, &parameters);
  SceneLoadOptions options;
  RegisterParameters(&options, &parameters);
  nbv::ParameterCli parameter_cli;
  for (CLI::App* command : {info, snippet, topview, export_mps})
    parameter_cli.AddTo(command, "snippet parameters (snippets.*) and scene.world_bound_m");
  CLI11_PARSE(app, argc, argv);

  try {
    parameter_cli.Apply(&parameters);
    if (parameter_cli.print_config) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    if (!mesh.empty()) options.mesh_path = mesh;
    options.require_points = !*info;
    const AriaScene scene = LoadAriaScene(directory, options);
    const Snippetizer snippetizer(scene, snippet_options);
    if (*info) {
      std::cout << SceneInfoJson(scene, snippetizer, ReadEntities(directory, options.world_bound_m))
                << "\n";
    } else if (*export_mps) {
      if (std::filesystem::exists(out) && !std::filesystem::is_empty(out))
        throw nbv::ConfigError(out + ": exists and is not empty; give a new directory");
      if (!mesh_out.empty() && !scene.mesh_path)
        throw nbv::ParseError(directory, "no GT mesh to copy to --mesh-out");
      WriteMpsLayout(scene, out);
      if (!mesh_out.empty()) nbv::WriteFileAtomically(mesh_out, nbv::ReadFile(*scene.mesh_path));
      std::cout << "{\"out\": \"" << out << "\", \"layout\": \"mps\", \"mesh\": \"" << mesh_out
                << "\"}\n";
    } else if (*topview) {
      WriteTopView(scene,
                   snippetizer,
                   ReadEntities(directory, options.world_bound_m),
                   topview->count("--snippet") > 0 ? index : -1,
                   out);
      std::cout << "{\"out\": \"" << out << "\"}\n";
    } else {
      const Snippet selected = snippetizer.Make(index);
      nbv::geometry::WritePointCloud(out, selected.points_world, SnippetPointAttributes(selected));
      std::cout << "{\"snippet\": " << index << ", \"points\": " << selected.num_points()
                << ", \"point_source\": \"" << ToString(selected.point_source) << "\", \"out\": \""
                << out << "\"}\n";
    }
  } catch (const std::exception& error) {
    std::cerr << "nbv_scene: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}

// SPDX-License-Identifier: Apache-2.0
// nbv_scene: inspect an Aria scene (ASE or MPS layout) and its 2 s snippets.
#include <CLI/CLI.hpp>

#include <iostream>

#include "aria/scene_info.h"

int main(int argc, char** argv) {
  using namespace nbv::aria;
  CLI::App app{"Inspect an Aria scene directory (ASE or MPS layout) and its 2 s snippets."};
  app.require_subcommand(1);
  std::string directory, mesh, out;
  int index = 0;
  CLI::App* info = app.add_subcommand("info", "Print a JSON summary of the scene");
  info->add_option("DIR", directory, "Scene directory")->required();
  info->add_option("--mesh", mesh, "GT mesh PLY (default: scene_ply_<id>.ply in DIR)");
  CLI::App* snippet = app.add_subcommand("snippet", "Write one snippet's points P_t as a PLY point cloud");
  snippet->add_option("DIR", directory, "Scene directory")->required();
  snippet->add_option("--index", index, "Snippet index")->required();
  snippet->add_option("--out", out, "Output PLY path")->required();
  CLI11_PARSE(app, argc, argv);

  try {
    SceneLoadOptions options;
    if (!mesh.empty()) options.mesh_path = mesh;
    const AriaScene scene = LoadAriaScene(directory, options);
    const Snippetizer snippetizer(scene, SnippetOptions{});
    if (*info) {
      std::cout << SceneInfoJson(scene, snippetizer) << "\n";
    } else {
      const Snippet selected = snippetizer.Make(index);
      WriteSnippetPly(selected, out);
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

// SPDX-License-Identifier: Apache-2.0
#include "oracle/job/label_dump.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "aria/scene_info.h"
#include "geometry/ply_io.h"
#include "oracle/job/label_figures.h"
#include "oracle/labels_json.h"
#include "oracle/mesh_crop.h"
#include "util/atomic_file.h"
#include "util/npy.h"

namespace nbv::oracle {

void WriteSnippetDump(const std::string& directory,
                      const aria::Snippet& snippet,
                      const SnippetLabels& labels,
                      const geometry::TriangleMesh& mesh,
                      const geometry::CameraModel& camera,
                      bool with_depths,
                      geometry::PointCloudFormat cloud_format) {
  const std::string id = SnippetFileId(snippet.index);
  geometry::WritePointCloud(
      directory + "/points_" + id + geometry::PointCloudExtension(cloud_format),
      snippet.points_world,
      aria::SnippetPointAttributes(snippet));
  if (labels.valid)
    geometry::WritePly(directory + "/mesh_" + id + ".ply", CropMesh(mesh, labels.scoring_box).mesh);
  nlohmann::json dump = nlohmann::json::parse(SnippetLabelsJsonLine(labels, snippet, camera));
  dump["conventions"] = {
      {"poses", "T_world_cam maps camera points to world, 4x4 row-major"},
      {"camera_frame",
       "RDF: x right, y down, z forward (the paper's LUF frame turned 180 deg about z)"},
      {"pixels",
       "(u, v) = (0, 0) is the centre of the top-left pixel; ray = unproject(u, v) in the camera "
       "frame"},
      {"depth",
       "depth_<s>.npy float32 [candidates, height, width]: z along the optical axis in metres, 0 = "
       "invalid; "
       "point = T_world_cam * (ray * depth / ray.z)"},
      {"chamfer",
       "squared point-triangle distances; accuracy over points, completeness over cropped-mesh "
       "faces"}};
  WriteFileAtomically(directory + "/candidates_" + id + ".json", dump.dump(1) + "\n");
  if (with_depths && !labels.renders.empty()) {
    std::vector<float> depths;
    for (const CandidateRender& render : labels.renders)
      depths.insert(depths.end(), render.depth_m.begin(), render.depth_m.end());
    WriteFileAtomically(
        directory + "/depth_" + std::string(id) + ".npy",
        NpyBytes<float>(
            {static_cast<int64_t>(labels.renders.size()), camera.height(), camera.width()},
            depths));
  }
}

}  // namespace nbv::oracle

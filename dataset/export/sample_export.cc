// SPDX-License-Identifier: Apache-2.0
#include "dataset/export/sample_export.h"

#include <filesystem>

#include "aria/scene_info.h"
#include "dataset/labeled_sample.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::dataset {
namespace {

// The camera-frame rays of every pixel centre, row-major, the same for every candidate.
std::vector<Eigen::Vector3d> PixelRays(const geometry::CameraModel& camera) {
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(static_cast<size_t>(camera.width()) * camera.height());
  for (int v = 0; v < camera.height(); ++v)
    for (int u = 0; u < camera.width(); ++u)
      rays.push_back(camera.Unproject(Eigen::Vector2d(u, v)));
  return rays;
}

std::vector<Eigen::Vector3f> BackprojectDepth(const std::vector<Eigen::Vector3d>& rays,
                                              const geometry::Rigid3d& T_world_cam,
                                              const float* depth) {
  std::vector<Eigen::Vector3f> points;
  for (size_t pixel = 0; pixel < rays.size(); ++pixel) {
    const float z = depth[pixel];
    if (!(z > 0.0f)) continue;
    points.push_back((T_world_cam * (rays[pixel] * (z / rays[pixel].z()))).cast<float>());
  }
  return points;
}

}  // namespace

void ExportSample(const store::StoreReader& reader,
                  const std::string& key,
                  const std::string& out_dir,
                  const ExportOptions& options) {
  const store::LoadedSample sample = reader.Load(key);
  const LabeledSnippet labeled = ReadLabeledSample(sample);
  std::vector<float> depths;
  if (options.candidate_clouds) {
    if (!sample.Has("depths"))
      throw ConfigError("sample " + key +
                        " has no depths block: candidate clouds need a store written with "
                        "--store-blocks depths");
    depths = sample.Values<float>("depths");
  }
  const std::string ext = geometry::PointCloudExtension(options.cloud_format);
  const std::string prefix = out_dir + "/" + key;
  std::filesystem::create_directories(out_dir);

  const aria::Snippet& snippet = labeled.snippet;
  geometry::WritePointCloud(
      prefix + "_points" + ext, snippet.points_world, aria::SnippetPointAttributes(snippet));
  const std::vector<oracle::CandidateLabel>& candidates = labeled.labels.candidates;
  std::vector<Eigen::Vector3f> centres;
  std::vector<float> rri;
  for (const oracle::CandidateLabel& candidate : candidates) {
    centres.push_back(candidate.T_world_cam.translation.cast<float>());
    rri.push_back(static_cast<float>(candidate.rri));
  }
  geometry::WritePointCloud(prefix + "_candidates" + ext, centres, {{"rri", rri}});
  if (options.candidate_clouds) {
    const geometry::CameraModel& camera = labeled.camera;
    const size_t pixels = static_cast<size_t>(camera.width()) * camera.height();
    if (depths.size() != pixels * candidates.size())
      throw ParseError(key, 0, "depths", "not one camera image per kept candidate");
    const std::vector<Eigen::Vector3d> rays = PixelRays(camera);
    for (size_t c = 0; c < candidates.size(); ++c) {
      geometry::WritePointCloud(
          prefix + "_candidate_" + std::to_string(c) + ext,
          BackprojectDepth(rays, candidates[c].T_world_cam, depths.data() + c * pixels));
    }
  }
  WriteFileAtomically(prefix + "_meta.json", sample.Meta());
}

}  // namespace nbv::dataset

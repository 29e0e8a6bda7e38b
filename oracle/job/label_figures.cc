// SPDX-License-Identifier: Apache-2.0
#include "oracle/job/label_figures.h"

#include <algorithm>
#include <cstdio>

#include "viz/charts.h"
#include "viz/top_view.h"

namespace nbv::oracle {

std::string SnippetFileId(int snippet_index) {
  char id[16];
  std::snprintf(id, sizeof(id), "%06d", snippet_index);
  return id;
}

void WriteLabelFigures(const std::string& directory,
                       const aria::Snippet& snippet,
                       const SnippetLabels& labels,
                       const geometry::TriangleMesh& mesh,
                       const geometry::CameraModel& camera) {
  const std::string id = SnippetFileId(snippet.index);
  const std::string prefix = directory + "/";

  Eigen::AlignedBox2d area;
  const Eigen::Vector3d& reference = snippet.last_T_world_rig().translation;
  area.extend(Eigen::Vector2d(reference.x(), reference.y()) - Eigen::Vector2d::Constant(3.0));
  area.extend(Eigen::Vector2d(reference.x(), reference.y()) + Eigen::Vector2d::Constant(3.0));
  viz::TopView view(area, 120.0);
  view.DrawMesh(mesh);
  view.DrawPoints(snippet.points_world, 0.0, 2.5, 1);
  double low = 0, high = 1e-12;
  for (const CandidateLabel& c : labels.candidates) {
    low = std::min(low, c.rri);
    high = std::max(high, c.rri);
  }
  for (const Candidate& c : labels.candidate_set.shell) {
    if (c.rejection != RejectionReason::kNone)
      view.DrawCamera(c.T_world_cam, {170, 170, 170}, 0.15);
  }
  for (const CandidateLabel& c : labels.candidates) {
    const double t = (c.rri - low) / (high - low);
    view.DrawCamera(
        c.T_world_cam,
        {static_cast<unsigned char>(255 * t), 40, static_cast<unsigned char>(255 * (1 - t))},
        0.3);
  }
  view.DrawCamera(labels.candidate_set.T_world_reference, {0, 0, 0}, 0.5);
  view.DrawText("scene " + snippet.scene_id + " snippet " + std::to_string(snippet.index) + ": " +
                    std::to_string(labels.candidates.size()) + " candidates kept of " +
                    std::to_string(labels.candidate_set.shell.size()) + " (" +
                    ToString(labels.reason) + ")",
                0);
  view.Save(prefix + "topview_" + id + ".png");
  if (labels.candidates.empty()) return;

  std::vector<std::vector<float>> depths;
  std::vector<std::string> titles;
  std::vector<std::vector<float>> valid_depths;
  float far = 0.1f;
  for (size_t c = 0; c < labels.renders.size(); ++c) {
    if (c < 12) {
      depths.push_back(labels.renders[c].depth_m);
      char title[64];
      std::snprintf(title,
                    sizeof(title),
                    "#%d rri %.3f hit %.2f",
                    labels.candidates[c].shell_index,
                    labels.candidates[c].rri,
                    labels.candidates[c].hit_ratio);
      titles.push_back(title);
    }
    if (c < 9) {
      std::vector<float> values;
      for (const float d : labels.renders[c].depth_m) {
        if (d > 0) values.push_back(d);
      }
      valid_depths.push_back(values);
    }
    for (const float d : labels.renders[c].depth_m) far = std::max(far, d);
  }
  viz::SaveImageGrid(prefix + "depth_grid_" + id + ".png",
                     depths,
                     camera.width(),
                     camera.height(),
                     4,
                     0.0,
                     far,
                     titles);
  viz::SaveHistogramGrid(
      prefix + "depth_hist_" + id + ".png",
      valid_depths,
      std::vector<std::string>(titles.begin(), titles.begin() + std::min<size_t>(9, titles.size())),
      3,
      40,
      "candidate depth histograms (m), snippet " + std::to_string(snippet.index));
  std::vector<double> rris;
  for (const CandidateLabel& c : labels.candidates) rris.push_back(c.rri);
  const int best = static_cast<int>(std::max_element(rris.begin(), rris.end()) - rris.begin());
  viz::SaveBarChart(prefix + "rri_" + id + ".png",
                    rris,
                    "oracle RRI per candidate, snippet " + std::to_string(snippet.index) +
                        " (best: #" + std::to_string(labels.candidates[best].shell_index) + ")",
                    "candidates in draw order",
                    best);
}

}  // namespace nbv::oracle

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>

#include "aria/snippetizer.h"
#include "geometry/point_cloud_io/point_cloud_io.h"
#include "oracle/mesh_preparation.h"
#include "oracle/oracle_labeler.h"
#include "oracle/oracle_parameters.h"

namespace nbv::oracle {

// Labels the snippets of one scene into a JSONL file: what `nbv_label` runs.
struct LabelJobOptions {
  std::string scene_dir;
  std::string mesh_path;  // empty: the scene's scene_ply_<id>.ply
  int first_snippet = 0;  // [first, end) of the scene's snippets; end < 0 means all
  int end_snippet = -1;
  std::string out_path;  // labels.jsonl (<stem>.timings.jsonl and <stem>.config.yaml beside it);
                         // may be empty
  std::string dump_dir;  // empty: no dump
  bool dump_depths = false;
  geometry::PointCloudFormat dump_cloud_format = geometry::PointCloudFormat::kPly;
  std::string figures_dir;  // empty: no figures
};

struct LabelJobSummary {
  int snippets = 0, valid = 0, invalid = 0, skipped = 0;
  double seconds = 0;
  std::string scene_id;
};

// Called after each snippet with (done, total, seconds so far).
using ProgressCallback = std::function<void(int, int, double)>;

// Where labeled snippets go besides the JSONL file (the offline store): `done` says whether a
// snippet is already stored (it is then skipped: a resumed job redoes only what is missing),
// `consume` receives each valid labeled snippet.
struct LabelSink {
  // Called once the scene and its mesh have loaded, with the scene id and the labeler's mesh hash
  // (OracleLabeler::mesh_sha256), before any output is created: a sink that creates its own output
  // (a store) does it here, so that refused inputs leave nothing behind, and refuses a scene that
  // shares its id with another one already in it.
  std::function<void(const std::string& scene_id, const std::string& mesh_sha256)> begin;
  std::function<bool(const std::string& scene_id, int snippet_index)> done;
  std::function<void(const aria::Snippet&, const SnippetLabels&, const geometry::CameraModel&)>
      consume;
};

// Loads the scene and its prepared mesh, labels the snippets in order and writes the outputs
// atomically (each file appears complete or not at all). A snippet that fails is written as an
// invalid line with its reason, and the job goes on. `config_yaml` is recorded beside the labels.
// Throws ParseError / ConfigError for an unreadable scene or mesh, or a bad snippet range.
LabelJobSummary RunLabelJob(const LabelJobOptions& job,
                            const LabelerOptions& labeler,
                            const std::string& config_yaml,
                            const ProgressCallback& progress = {},
                            const LabelSink* sink = nullptr);

}  // namespace nbv::oracle

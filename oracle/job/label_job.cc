// SPDX-License-Identifier: Apache-2.0
#include "oracle/job/label_job.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "aria/entities.h"
#include "aria/scene.h"
#include "mapping/point_rules.h"
#include "oracle/job/label_dump.h"
#include "oracle/job/label_figures.h"
#include "oracle/job/label_viewer.h"
#include "oracle/labels_json.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::oracle {
namespace {

namespace fs = std::filesystem;

// "<dir>/<stem>" of labels.jsonl.
std::string Stem(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / p.stem()).string();
}

}  // namespace

LabelJobSummary RunLabelJob(const LabelJobOptions& job,
                            const LabelerOptions& labeler_options,
                            const std::string& config_yaml,
                            const ProgressCallback& progress,
                            const LabelSink* sink) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!labeler_options.Check(&error)) throw ConfigError(error);
  const OracleOptions& oracle = labeler_options.oracle;
  const MeshOptions& mesh_options = labeler_options.mesh;
  const aria::SnippetOptions& snippet_options = labeler_options.snippets;
  aria::SceneLoadOptions load = labeler_options.scene;
  if (!job.mesh_path.empty()) load.mesh_path = job.mesh_path;
  const aria::AriaScene scene = aria::LoadAriaScene(job.scene_dir, load);
  if (!scene.mesh_path)
    throw ParseError(job.scene_dir, "no GT mesh: give --mesh or add scene_ply_<id>.ply");
  const aria::Snippetizer snippetizer(scene, snippet_options);
  const int end = job.end_snippet < 0 ? snippetizer.num_snippets()
                                      : std::min(job.end_snippet, snippetizer.num_snippets());
  if (job.first_snippet < 0 || job.first_snippet > end) {
    throw ConfigError("snippet range " + std::to_string(job.first_snippet) + ":" +
                      std::to_string(job.end_snippet) +
                      " is outside the scene's 0:" + std::to_string(snippetizer.num_snippets()));
  }
  const PreparedMesh prepared = PrepareMesh(*scene.mesh_path, mesh_options, load.world_bound_m);
  if (prepared.rejected_cache_entry) {
    std::fprintf(stderr,
                 "[nbv_label] warning: the cached decimated mesh %s did not match its SHA-256; "
                 "rebuilt it\n",
                 prepared.cache_path.c_str());
  }
  const OracleLabeler labeler(prepared.mesh,
                              scene.RgbCamera(),
                              oracle,
                              oracle.entities.enabled()
                                  ? aria::ReadEntities(job.scene_dir, load.world_bound_m)
                                  : std::vector<aria::Entity>{});
  if (sink != nullptr && sink->begin) sink->begin(scene.scene_id, labeler.mesh_sha256());
  const bool write_jsonl = !job.out_path.empty();
  const std::string out_dir = write_jsonl ? fs::path(job.out_path).parent_path().string() : "";
  for (const std::string& dir : {out_dir, job.dump_dir, job.figures_dir}) {
    if (!dir.empty()) fs::create_directories(dir);
  }
  std::unique_ptr<AtomicFile> labels_file, times_file;
  if (write_jsonl) {
    labels_file = std::make_unique<AtomicFile>(job.out_path);
    times_file = std::make_unique<AtomicFile>(Stem(job.out_path) + ".timings.jsonl");
  }
  std::optional<geometry::TriangleMesh> display_mesh;  // drawn on every page of --figures
  // Point pruning: the map of the recording up to each snippet, every earlier snippet inserted
  // (those outside the range or already stored included), so that a snippet's candidates do not
  // depend on the range or on resuming.
  const bool point_pruning =
      ResolvePruning(oracle.candidates.pruning, true) == CandidatePruning::kPoints;
  std::optional<mapping::PointMap> map;
  if (point_pruning) {
    map.emplace(oracle.candidates.points);
    for (int index = 0; index < job.first_snippet; ++index) map->Insert(snippetizer.Make(index));
  }
  LabelJobSummary summary;
  summary.scene_id = scene.scene_id;
  const int total = end - job.first_snippet;
  for (int index = job.first_snippet; index < end; ++index) {
    const bool stored = sink != nullptr && sink->done && sink->done(scene.scene_id, index);
    if (stored && !point_pruning) {
      ++summary.skipped;
      continue;
    }
    const aria::Snippet snippet = snippetizer.Make(index);
    if (stored) {  // point pruning: into the map all the same
      map->Insert(snippet);
      ++summary.skipped;
      continue;
    }
    const SnippetLabels labels = map ? labeler.Label(snippet,
                                                     mapping::GeneratePointPrunedCandidates(
                                                         &*map, snippet, oracle.candidates))
                                     : labeler.Label(snippet);
    if (write_jsonl) {
      labels_file->Write(SnippetLabelsJsonLine(labels, snippet, labeler.camera()) + "\n");
      times_file->Write(SnippetTimesJsonLine(labels) + "\n");
    }
    if (sink != nullptr && sink->consume && labels.valid)
      sink->consume(snippet, labels, labeler.camera());
    if (!job.dump_dir.empty())
      WriteSnippetDump(job.dump_dir,
                       snippet,
                       labels,
                       prepared.mesh,
                       labeler.camera(),
                       job.dump_depths,
                       job.dump_cloud_format);
    if (!job.figures_dir.empty()) {
      WriteLabelFigures(job.figures_dir, snippet, labels, prepared.mesh, labeler.camera());
      if (!display_mesh) display_mesh = DisplayMesh(prepared.mesh);
      viz::WriteViewerPage(job.figures_dir + "/view_" + SnippetFileId(snippet.index) + ".html",
                           SnippetViewerData(snippet, &labels, *display_mesh, labeler.camera()),
                           viz::ViewerPageOptions());
    }
    ++summary.snippets;
    (labels.valid ? summary.valid : summary.invalid)++;
    if (progress) {
      progress(summary.snippets + summary.skipped,
               total,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  }
  if (write_jsonl) {
    WriteFileAtomically(Stem(job.out_path) + ".config.yaml", config_yaml);
    times_file->Commit();
    labels_file->Commit();  // last: the labels exist only once everything else is written
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace nbv::oracle

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "geometry/mesh_raycaster.h"
#include "oracle/candidate_generator.h"
#include "oracle/depth_renderer.h"
#include "oracle/entity_labels.h"
#include "oracle/rri_scorer.h"
#include "util/enum_names.h"

namespace nbv::oracle {

struct OracleOptions {
  CandidateOptions candidates;
  RenderOptions render;
  // The scoring box (union of occupancy bounds, candidate points and semi-dense points) grows by
  // this margin on every side before the mesh is cropped to it (m; the original uses none).
  double crop_margin_m = 0.0;
  EntityOptions entities;  // per-entity RRI (off by default)
  int num_threads = 2;     // rendering and scoring threads; labels are identical for any value

  bool Check(std::string* error) const;
};

// Why a snippet or a candidate has no usable label (kOk when it has one). Label files, stores and
// messages carry the names of LabelStatusNames(): ok, no_frames, non_finite_input,
// no_semidense_points, no_valid_candidates, empty_crop, no_candidates_generated (snippet), no_hits,
// non_finite (candidate).
enum class LabelStatus {
  kOk,
  kNoFrames,
  kNonFiniteInput,
  kNoSemidensePoints,
  kNoValidCandidates,
  kEmptyCrop,
  kNoCandidatesGenerated,
  kNoHits,
  kNonFinite,
  kNoGtMesh,  // the snippet's scene has no GT mesh (a real recording): nothing to label against
};
const EnumNames<LabelStatus>& LabelStatusNames();
std::string ToString(LabelStatus status);

// Oracle outcome for one candidate.
struct CandidateLabel {
  int shell_index = 0;
  geometry::Rigid3d T_world_cam;  // RDF camera frame (x right, y down, z forward)
  bool valid = false;
  LabelStatus reason = LabelStatus::kOk;  // kOk, or why not usable (kNoHits, kNonFinite)
  ChamferTerms after;                     // CD terms of P_t u P_q
  double rri = 0.0;
  int num_points = 0;      // |P_q|
  double hit_ratio = 0.0;  // valid pixels / camera pixels
  double rri_total = 0.0;  // eq. 51 over the snippet's entity labels (= rri * scene_weight + ...)
};

struct StageTimes {
  double candidates_ms = 0, render_ms = 0, point_to_mesh_ms = 0, mesh_to_points_ms = 0,
         total_ms = 0, entities_ms = 0;  // entities_ms: part of total_ms
};

// Oracle labels of one snippet (paper VI): candidates, their renders' scores and the shared terms.
struct SnippetLabels {
  std::string scene_id;
  int snippet_index = 0;
  std::string mesh_sha256;  // geometry::ContentSha256 of the mesh the labels were computed on
  bool valid = false;
  LabelStatus reason = LabelStatus::kOk;  // kOk, or why the snippet has no labels
  CandidateSet candidate_set;             // the whole shell with rejection reasons
  ChamferTerms before;                    // CD terms of P_t
  int num_semidense_points = 0;
  int crop_faces = 0;
  Eigen::AlignedBox3d scoring_box;
  std::vector<CandidateLabel> candidates;  // one per kept candidate, in draw order
  std::vector<CandidateRender> renders;  // same order (depth maps, points); for --dump and figures
  // With options.entities enabled (entities_labeled): the selected entities' RRI_e, in uid order
  // (docs/entities.md), and each candidate's rri_total.
  bool entities_labeled = false;
  std::vector<EntityLabel> entities;
  StageTimes times;  // wall-clock; reported beside, never inside, the labels
};

// Labels snippets of one scene against its (prepared) GT mesh. Construction builds the mesh BVH
// once per scene. Label() is const and deterministic: bit-identical labels for any num_threads.
// The mesh must outlive the labeler.
class OracleLabeler {
 public:
  // rgb: the calibration the candidate camera is derived from; entities: the scene's objects, which
  // options.entities selects from. Throws ConfigError for bad options.
  OracleLabeler(const geometry::TriangleMesh& mesh,
                const geometry::CameraCalibration& rgb,
                const OracleOptions& options,
                std::vector<aria::Entity> entities = {});
  ~OracleLabeler();

  // Never throws for bad snippet data: returns valid = false with a reason (no semi-dense
  // points, non-finite input, no valid candidates, empty crop); only episode fields that
  // contradict the index (GenerateSnippetCandidates) are a ConfigError.
  SnippetLabels Label(const aria::Snippet& snippet) const;
  // The same with candidates generated elsewhere (the candidate_generator component) from the same
  // options; `candidates` must be GenerateCandidates' result for this snippet.
  SnippetLabels Label(const aria::Snippet& snippet, const CandidateSet& candidates) const;

  const geometry::CameraModel& camera() const { return camera_; }
  const OracleOptions& options() const { return options_; }
  const std::string& mesh_sha256() const { return mesh_sha256_; }

 private:
  SnippetLabels LabelImpl(const aria::Snippet& snippet, const CandidateSet* candidates) const;

  const geometry::TriangleMesh& mesh_;
  OracleOptions options_;
  geometry::CameraModel camera_;
  std::string mesh_sha256_;
  std::vector<aria::Entity> entities_;
  std::unique_ptr<geometry::MeshRaycaster> raycaster_;
};

}  // namespace nbv::oracle

// SPDX-License-Identifier: Apache-2.0
#include "guidance/guide.h"

#include "geometry/mesh_raycaster.h"
#include "mapping/point_rules.h"
#include "oracle/depth_renderer.h"
#include "oracle/mesh_preparation.h"
#include "util/errors.h"
#include "vin/net/vin_scorer.h"

namespace nbv::guidance {

Recommendation ScoreAndRecommend(vin::VinScorer& scorer,
                                 const aria::Snippet& snippet,
                                 const oracle::CandidateSet& candidates,
                                 const geometry::CameraModel& camera) {
  if (candidates.kept.empty())
    return Recommend(snippet, candidates, {{}, {}, {}}, scorer.model_id());
  const vin::CandidateScores scores =
      scorer.Score(snippet, candidates.T_world_reference, candidates.KeptPoses(), camera);
  return Recommend(snippet,
                   candidates,
                   {scores.expected_score, scores.expected_rri, scores.valid},
                   scorer.model_id());
}

bool GuideOptions::Check(std::string* error) const {
  return labeler.Check(error) && features.Check(error);
}

void RegisterParameters(GuideOptions* options, ParameterSet* parameters) {
  oracle::RegisterParameters(&options->labeler, parameters);
  vin::RegisterParameters(&options->features, parameters);
}

struct Guide::Scorer {
  Scorer(const std::string& model_dir, const vin::FeatureOptions& features)
      : vin(model_dir.empty() ? vin::DefaultModelDir() : model_dir, features) {}
  vin::VinScorer vin;
  geometry::CameraModel camera = geometry::CameraModel::Pinhole(1, 1, 0, 0, 1, 1);
  std::optional<geometry::TriangleMesh> mesh;  // mesh pruning only
  std::unique_ptr<geometry::MeshRaycaster> raycaster;
};

Guide::Guide(const std::string& scene_dir,
             const std::string& mesh_path,
             const GuideOptions& options)
    : options_(options), map_(options.labeler.oracle.candidates.points) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  aria::SceneLoadOptions load = options.labeler.scene;
  if (!mesh_path.empty()) load.mesh_path = mesh_path;
  scene_ = std::make_unique<aria::AriaScene>(aria::LoadAriaScene(scene_dir, load));
  snippetizer_ = std::make_unique<aria::Snippetizer>(*scene_, options.labeler.snippets);
  // A scene's own mesh is used only when asked for: guidance is mesh-free unless told otherwise.
  const bool mesh_given = !mesh_path.empty();
  pruning_ = oracle::ResolvePruning(options.labeler.oracle.candidates.pruning, mesh_given);
  scorer_ = std::make_unique<Scorer>(options.model_dir, options.features);
  scorer_->camera = oracle::CandidateCamera(scene_->RgbCamera(), options.labeler.oracle.render);
  if (pruning_ == oracle::CandidatePruning::kMesh) {
    scorer_->mesh =
        oracle::PrepareMesh(*scene_->mesh_path, options.labeler.mesh, load.world_bound_m).mesh;
    scorer_->raycaster = std::make_unique<geometry::MeshRaycaster>(*scorer_->mesh);
  }
  // Recording time counts from the first trajectory row, as sensor_replay's realtime pace does.
  if (!scene_->trajectory.poses.empty()) start_us_ = scene_->trajectory.poses.front().timestamp_us;
}

Guide::~Guide() = default;

const std::string& Guide::model_id() const { return scorer_->vin.model_id(); }

void Guide::Skip(const aria::Snippet& snippet) {
  if (pruning_ == oracle::CandidatePruning::kPoints) map_.Insert(snippet);
}

Recommendation Guide::Update(const aria::Snippet& snippet) {
  const oracle::CandidateOptions& candidates = options_.labeler.oracle.candidates;
  try {
    const oracle::CandidateSet set =
        pruning_ == oracle::CandidatePruning::kMesh
            ? oracle::GenerateSnippetCandidates(snippet, *scorer_->raycaster, candidates)
            : mapping::GeneratePointPrunedCandidates(&map_, snippet, candidates);
    return ScoreAndRecommend(scorer_->vin, snippet, set, scorer_->camera);
  } catch (const std::exception& error) {
    return NoRecommendation(snippet, error.what());
  }
}

}  // namespace nbv::guidance

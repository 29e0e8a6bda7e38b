// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "guidance/recommendation.h"
#include "mapping/point_map.h"
#include "oracle/oracle_parameters.h"
#include "vin/features/vin_features.h"

namespace nbv::vin {
class VinScorer;
}

namespace nbv::guidance {

struct GuideOptions {
  // snippets.* (the stride is the update rate: 1 frame = 10 Hz), candidates.* (pruning and the
  // point rules), render.* (the candidate camera), scene.*.
  oracle::LabelerOptions labeler;
  vin::FeatureOptions features;
  std::string model_dir;  // a run of nbv_vin train; empty: the committed default model

  bool Check(std::string* error) const;
};

// The VIN's scores of the set's kept candidates (none scored when none is kept) and the
// recommendation from them: what nbv_guide and nbv_guide eval make of a pruned set.
Recommendation ScoreAndRecommend(vin::VinScorer& scorer,
                                 const aria::Snippet& snippet,
                                 const oracle::CandidateSet& candidates,
                                 const geometry::CameraModel& camera);

// Registers the labeler's and the features' parameters (the keys candidate_generator and
// vin_scorer read, so one YAML file configures both paths).
void RegisterParameters(GuideOptions* options, ParameterSet* parameters);

// Mesh-free guidance in one process, the library calls of the DDS path (candidate_generator's
// point pruning, vin_scorer's scores, the same Recommend): one recommendation per snippet, in
// order. With a mesh (candidates.pruning = mesh, or auto and `mesh_path` given) the shells are
// pruned against it instead; the shells are the same either way. Not thread-safe.
class Guide {
 public:
  // Throws ParseError / ConfigError naming the file or field for an unusable scene, calibration,
  // mesh or model.
  Guide(const std::string& scene_dir, const std::string& mesh_path, const GuideOptions& options);
  ~Guide();

  const aria::AriaScene& scene() const { return *scene_; }
  int num_snippets() const { return snippetizer_->num_snippets(); }
  const std::string& model_id() const;
  oracle::CandidatePruning pruning() const { return pruning_; }
  const mapping::PointMap& map() const { return map_; }
  // The recording time of the first trajectory frame (instruction lines count from it).
  int64_t start_us() const { return start_us_; }
  aria::Snippet MakeSnippet(int index) const { return snippetizer_->Make(index); }

  // The recommendation for `snippet`; call with the recording's snippets in order (the point map
  // grows with each). Never throws for a snippet it cannot score: the recommendation says why.
  Recommendation Update(const aria::Snippet& snippet);
  // Adds a snippet to the point map without scoring it (the snippets before an update range).
  void Skip(const aria::Snippet& snippet);

 private:
  struct Scorer;
  GuideOptions options_;
  std::unique_ptr<aria::AriaScene> scene_;
  std::unique_ptr<aria::Snippetizer> snippetizer_;
  oracle::CandidatePruning pruning_;
  std::unique_ptr<Scorer> scorer_;
  mapping::PointMap map_;
  int64_t start_us_ = 0;
};

}  // namespace nbv::guidance

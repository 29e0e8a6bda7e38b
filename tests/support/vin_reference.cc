// SPDX-License-Identifier: Apache-2.0
#include "tests/support/vin_reference.h"

#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "geometry/mesh_raycaster.h"
#include "oracle/candidate_generator.h"
#include "oracle/depth_renderer.h"
#include "oracle/mesh_preparation.h"
#include "vin/net/vin_scorer.h"

namespace nbv::testing {

ReferenceScores ScoreInProcess(const std::string& scene_dir,
                               const std::string& run_dir,
                               int snippet) {
  const aria::AriaScene scene = aria::LoadAriaScene(scene_dir);
  const aria::Snippet made = aria::Snippetizer(scene, aria::SnippetOptions{}).Make(snippet);
  const oracle::PreparedMesh mesh = oracle::PrepareMesh(*scene.mesh_path, oracle::MeshOptions{});
  const geometry::MeshRaycaster raycaster(mesh.mesh);
  const oracle::CandidateSet set =
      oracle::GenerateSnippetCandidates(made, raycaster, oracle::CandidateOptions{});
  const geometry::CameraModel camera =
      oracle::CandidateCamera(scene.RgbCamera(), oracle::RenderOptions{});
  // The process-wide setup vin_scorer runs with: the BLAS underneath LibTorch single-threaded,
  // whose thread count moves the last bits of a product on some CPUs.
  vin::ConfigureCpuRuntime(vin::FeatureOptions{}.num_threads);
  const vin::CandidateScores scores =
      vin::VinScorer(run_dir).Score(made, set.T_world_reference, set.KeptPoses(), camera);
  return {scores.expected_score, scores.expected_rri, scores.best_index};
}

}  // namespace nbv::testing

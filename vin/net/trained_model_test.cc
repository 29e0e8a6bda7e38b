// SPDX-License-Identifier: Apache-2.0
#include "vin/net/trained_model.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/fake_sample.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/sha256.h"
#include "vin/net/vin_inputs.h"
#include "vin/net/vin_scorer.h"

namespace nbv::vin {
namespace {

namespace fs = std::filesystem;

void CopyRunFiles(const std::string& from, const std::string& to) {
  fs::create_directories(to);
  for (const char* file : {"model.pt", "bin_values.pt", "bins.json", "config.json"})
    fs::copy_file(from + "/" + file, to + "/" + file);
}

// Another run of the committed model's shape and bins: every weight and bin value scaled by
// 1 + `scale`, so its predictions differ from the committed model's.
std::string PerturbedRun(const std::string& dir, double scale) {
  CopyRunFiles(DefaultModelDir(), dir);
  TrainedRun run = LoadTrainedRun(DefaultModelDir());
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : run.model->parameters()) p.mul_(1.0 + scale);
  for (torch::Tensor& p : run.bin_values->parameters()) p.mul_(1.0 - scale);
  torch::save(run.model, dir + "/model.pt");
  torch::save(run.bin_values, dir + "/bin_values.pt");
  return dir;
}

CandidateScores ScoreFake(const std::string& model_dir) {
  const testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene0", 0);
  const std::vector<geometry::Rigid3d> poses = fake.labels.candidate_set.KeptPoses();
  REQUIRE(poses.size() > 1);
  VinScorer scorer(model_dir);
  return scorer.Score(
      fake.snippet, fake.labels.candidate_set.T_world_reference, poses, fake.camera);
}

// No "<name>.tmp.<pid>" sibling left in `dir`.
bool NoTemporaryIn(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) return false;
  }
  return true;
}

void WriteEnsembleJson(const std::string& dir, const nlohmann::json& json) {
  fs::create_directories(dir);
  WriteFileAtomically(dir + "/" + kEnsembleFile, json.dump());
}

TEST_CASE("TrainedModel of a run predicts what the run's network gives, bit for bit", "[vin]") {
  TrainedModel model(DefaultModelDir());
  CHECK(model.num_members() == 1);
  CHECK(model.id() == "default@" + Sha256OfFile(DefaultModelDir() + "/model.pt").substr(0, 12));
  TrainedRun run = LoadTrainedRun(DefaultModelDir());
  CHECK(model.shape().ToJson() == run.shape.ToJson());
  CHECK(model.bins().ToJson() == run.bins.ToJson());
  const testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene0", 0);
  const std::vector<geometry::Rigid3d> poses = fake.labels.candidate_set.KeptPoses();
  const SnippetFeatures features =
      ComputeSnippetFeatures(fake.snippet, poses, fake.camera, FeatureOptions{});
  const c10::InferenceMode inference;
  const VinInputs inputs = MakeInputs(features,
                                      run.shape.pool_grid,
                                      fake.labels.candidate_set.T_world_reference,
                                      fake.snippet.T_world_rig,
                                      poses);
  const Prediction prediction = model.Predict(inputs);
  const VinOutputs out = run.model->forward(inputs);
  CHECK(torch::equal(prediction.probabilities, out.probabilities));
  CHECK(torch::equal(prediction.expected_normalized, out.expected_normalized));
  CHECK(torch::equal(prediction.expected_rri, run.bin_values->ExpectedRri(out.probabilities)));
}

TEST_CASE("An ensemble predicts the mean of its members' scores, RRIs and probabilities", "[vin]") {
  testing::TempDir dir;
  const std::string other = PerturbedRun(dir.File("other"), 0.05);
  const std::string written_id = WriteEnsemble({DefaultModelDir(), other}, dir.File("pair"));
  const CandidateScores a = ScoreFake(DefaultModelDir());
  const CandidateScores b = ScoreFake(other);
  const CandidateScores mean = ScoreFake(dir.File("pair"));
  REQUIRE(a.expected_score.size() == b.expected_score.size());
  REQUIRE(mean.expected_score.size() == a.expected_score.size());
  REQUIRE(mean.probabilities.size() == a.probabilities.size());
  double largest_difference = 0;
  for (size_t c = 0; c < a.expected_score.size(); ++c) {
    largest_difference =
        std::max(largest_difference, std::abs(double(a.expected_score[c]) - b.expected_score[c]));
    CHECK(mean.expected_score[c] ==
          Approx((a.expected_score[c] + b.expected_score[c]) / 2.0).margin(1e-6));
    CHECK(mean.expected_rri[c] ==
          Approx((a.expected_rri[c] + b.expected_rri[c]) / 2.0).margin(1e-6));
    CHECK(mean.valid[c] == a.valid[c]);
  }
  CHECK(largest_difference > 1e-3);  // the members disagree, so the mean is a test
  for (size_t i = 0; i < a.probabilities.size(); ++i) {
    CHECK(mean.probabilities[i] ==
          Approx((a.probabilities[i] + b.probabilities[i]) / 2.0).margin(1e-6));
  }
  int best = -1;
  for (size_t c = 0; c < mean.expected_score.size(); ++c) {
    if (mean.valid[c] && (best < 0 || mean.expected_score[c] > mean.expected_score[best]))
      best = static_cast<int>(c);
  }
  CHECK(mean.best_index == best);

  // Self-contained: the members were copied, the id names the member set in its order.
  CHECK(fs::is_regular_file(dir.File("pair/members/0-default/model.pt")));
  CHECK(fs::is_regular_file(dir.File("pair/members/1-other/bin_values.pt")));
  const std::string digests =
      Sha256OfFile(DefaultModelDir() + "/model.pt") + Sha256OfFile(other + "/model.pt");
  CHECK(TrainedModel(dir.File("pair")).id() == "pair@" + Sha256Hex(digests).substr(0, 12));
  CHECK(written_id == TrainedModel(dir.File("pair")).id());
  CHECK(TrainedModel(dir.File("pair/")).id() == TrainedModel(dir.File("pair")).id());
  WriteEnsemble({other, DefaultModelDir()}, dir.File("swapped"));
  CHECK(TrainedModel(dir.File("swapped")).id() != TrainedModel(dir.File("pair")).id());
  CHECK(MemberRunDirs(dir.File("pair")).size() == 2);
  CHECK(ModelShape(dir.File("pair")).ToJson() == LoadTrainedRun(other).shape.ToJson());
}

TEST_CASE("WriteEnsemble refuses runs that do not belong together and leaves nothing", "[vin]") {
  testing::TempDir dir;
  const std::string other = PerturbedRun(dir.File("other"), 0.05);
  CHECK_THROWS_WITH(WriteEnsemble({other}, dir.File("e")), Catch::Contains("needs 2 to 16 runs"));
  CHECK_THROWS_WITH(WriteEnsemble({other, dir.File("./other")}, dir.File("e")),
                    Catch::Contains("given twice"));
  CHECK_THROWS_WITH(WriteEnsemble({other, dir.File("missing")}, dir.File("e")),
                    Catch::Contains("missing: no such run directory"));
  CHECK_THROWS_WITH(WriteEnsemble({DefaultModelDir(), DefaultEntityModelDir()}, dir.File("e")),
                    Catch::Contains("another network shape"));
  // Bins fitted on another split.
  CopyRunFiles(DefaultModelDir(), dir.File("rebinned"));
  nlohmann::json bins = nlohmann::json::parse(ReadFile(dir.File("rebinned/bins.json")));
  bins["edges"][0] = bins["edges"][0].get<double>() * 0.5;
  WriteFileAtomically(dir.File("rebinned/bins.json"), bins.dump());
  CHECK_THROWS_WITH(
      WriteEnsemble({other, dir.File("rebinned")}, dir.File("e")),
      Catch::Contains("other bin edges") && Catch::Contains("cannot make an ensemble of"));
  CHECK_FALSE(fs::exists(dir.File("e")));
  CHECK(NoTemporaryIn(dir.path()));

  WriteEnsemble({other, DefaultModelDir()}, dir.File("e"));
  CHECK_THROWS_WITH(WriteEnsemble({other, DefaultModelDir()}, dir.File("e")),
                    Catch::Contains("exists already"));
  CHECK_THROWS_WITH(WriteEnsemble({dir.File("e"), other}, dir.File("f")),
                    Catch::Contains("is an ensemble; give its member runs"));
}

TEST_CASE("A hand-written ensemble.json is checked field by field", "[vin]") {
  testing::TempDir dir;
  const std::string other = PerturbedRun(dir.File("other"), 0.05);
  const std::string path = dir.File("e/ensemble.json");
  WriteEnsembleJson(dir.File("e"), nlohmann::json{{"runs", {"../other"}}});
  CHECK_THROWS_WITH(TrainedModel(dir.File("e")),
                    Catch::Contains(path) && Catch::Contains("members"));
  WriteFileAtomically(path, "{\"members\": [");
  CHECK_THROWS_WITH(TrainedModel(dir.File("e")), Catch::Contains(path));
  WriteEnsembleJson(dir.File("e"), nlohmann::json{{"members", nlohmann::json::array()}});
  CHECK_THROWS_WITH(TrainedModel(dir.File("e")), Catch::Contains("0 members; expected 1 to 16"));
  WriteEnsembleJson(dir.File("e"),
                    nlohmann::json{{"members", std::vector<std::string>(17, "../other")}});
  CHECK_THROWS_WITH(TrainedModel(dir.File("e")), Catch::Contains("17 members"));
  WriteEnsembleJson(dir.File("e"), nlohmann::json{{"members", {"../other", 3}}});
  CHECK_THROWS_WITH(TrainedModel(dir.File("e")), Catch::Contains("members[1]"));
  WriteEnsembleJson(dir.File("e"), nlohmann::json{{"members", {"../other", "../x/../other"}}});
  CHECK_THROWS_WITH(TrainedModel(dir.File("e")),
                    Catch::Contains("members[1]") && Catch::Contains("listed twice"));
  WriteEnsembleJson(dir.File("inner"), nlohmann::json{{"members", {"../other"}}});
  WriteEnsembleJson(dir.File("e"), nlohmann::json{{"members", {"../inner"}}});
  CHECK_THROWS_WITH(TrainedModel(dir.File("e")), Catch::Contains("is an ensemble itself"));
  // One member by hand: a valid ensemble of one, the member's predictions.
  WriteEnsembleJson(dir.File("e"), nlohmann::json{{"members", {"../other"}}});
  const CandidateScores one = ScoreFake(dir.File("e"));
  const CandidateScores direct = ScoreFake(other);
  CHECK(one.expected_score == direct.expected_score);
}

}  // namespace
}  // namespace nbv::vin

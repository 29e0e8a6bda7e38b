// SPDX-License-Identifier: Apache-2.0
#include "tests/support/fake_sample.h"

#include "store/store_writer.h"
#include "util/random.h"
#include "util/sha256.h"

namespace nbv::testing {

FakeLabeledSnippet MakeFakeLabeledSnippet(const std::string& scene_id, int snippet_index) {
  FakeLabeledSnippet fake;
  Rng rng(DeriveSeed(HashString(scene_id), static_cast<uint64_t>(snippet_index)));
  aria::Snippet& s = fake.snippet;
  s.scene_id = scene_id;
  s.index = snippet_index;
  for (int f = 0; f < 20; ++f) {
    s.timestamps_us.push_back(100000LL * (10 * snippet_index + f));
    s.T_world_rig.emplace_back(
        Eigen::Quaterniond(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()),
        Eigen::Vector3d(rng.Uniform(), rng.Uniform(), 1.6));
  }
  const int points = 50 + static_cast<int>(rng.UniformInt(100));
  for (int i = 0; i < points; ++i) {
    s.point_uids.push_back(static_cast<uint64_t>(i));
    s.points_world.emplace_back(rng.Uniform(), rng.Uniform(), rng.Uniform());
    s.inv_dist_std.push_back(static_cast<float>(rng.Uniform(0, 0.01)));
    s.dist_std.push_back(static_cast<float>(rng.Uniform(0, 0.05)));
    s.num_observations.push_back(1 + static_cast<int32_t>(rng.UniformInt(9)));
    s.occupancy_bounds.extend(s.points_world.back().cast<double>());
  }
  oracle::SnippetLabels& l = fake.labels;
  l.scene_id = scene_id;
  l.mesh_sha256 = Sha256Hex("mesh of scene " + scene_id);
  l.snippet_index = snippet_index;
  l.valid = true;
  l.reason = oracle::LabelStatus::kOk;
  l.num_semidense_points = points;
  l.before = {0.01, 1.5, points};
  l.candidate_set.T_world_reference = s.T_world_rig.back();
  l.candidate_set.T_world_sampling = s.T_world_rig.back();
  const int count = 5 + static_cast<int>(rng.UniformInt(8));
  for (int c = 0; c < count; ++c) {
    oracle::Candidate candidate;
    candidate.shell_index = 2 * c;
    candidate.T_world_cam = geometry::Rigid3d(
        Eigen::Quaterniond(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()),
        Eigen::Vector3d(rng.Uniform(), rng.Uniform(), rng.Uniform()));
    l.candidate_set.shell.push_back(candidate);
    oracle::Candidate rejected = candidate;  // every other shell draw was pruned
    rejected.shell_index = 2 * c + 1;
    rejected.rejection = oracle::RejectionReason::kTooCloseToMesh;
    l.candidate_set.shell.push_back(rejected);
    l.candidate_set.kept.push_back(2 * c);
    oracle::CandidateLabel label;
    label.shell_index = 2 * c;
    label.T_world_cam = candidate.T_world_cam;
    label.valid = c % 4 != 3;
    label.reason = label.valid ? oracle::LabelStatus::kOk : oracle::LabelStatus::kNoHits;
    label.rri = rng.Uniform(0, 0.8);
    label.after = {0.009, 1.5 * (1 - label.rri), points + 40};
    label.num_points = 40;
    label.hit_ratio = rng.Uniform();
    l.candidates.push_back(label);
    oracle::CandidateRender render;
    render.depth_m.resize(static_cast<size_t>(fake.camera.width() * fake.camera.height()));
    for (float& d : render.depth_m) d = static_cast<float>(rng.Uniform(0, 5));
    l.renders.push_back(render);
  }
  return fake;
}

store::Sample FakeSample(const std::string& scene_id, int snippet_index, bool with_blocks) {
  const FakeLabeledSnippet fake = MakeFakeLabeledSnippet(scene_id, snippet_index);
  return dataset::MakeSample(fake.snippet,
                             fake.labels,
                             fake.camera,
                             with_blocks ? std::vector<std::string>{"depths", "vin_features"}
                                         : std::vector<std::string>{});
}

void WriteFakeTrainStore(const std::string& dir, int samples, int scenes) {
  store::StoreOptions options;
  options.blocks = {"vin_features"};
  options.train_fraction = 1.0;
  options.val_fraction = 0.0;
  store::StoreWriter writer(dir, options);
  for (int i = 0; i < samples; ++i)
    writer.Add(FakeSample("scene" + std::to_string(i % scenes), i, true));
  writer.Finalize();
}

}  // namespace nbv::testing

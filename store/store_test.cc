// SPDX-License-Identifier: Apache-2.0
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "store/sample_schema.h"
#include "store/store_reader.h"
#include "store/store_verify.h"
#include "store/store_writer.h"
#include "tests/support/fake_sample.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/sha256.h"
#include "util/tar_io.h"
#include "util/zstd_codec.h"

namespace nbv::store {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

StoreOptions SmallShards() {
  StoreOptions options;
  options.samples_per_shard = 3;
  return options;
}

// Writes samples (scene i % scenes, snippet i) in the given order and finalises.
void BuildStore(const std::string& dir,
                const std::vector<int>& order,
                int scenes = 4,
                StoreOptions options = SmallShards()) {
  StoreWriter writer(dir, options);
  for (const int i : order)
    CHECK(writer.Add(
        testing::FakeSample("scene" + std::to_string(i % scenes), i, !options.blocks.empty())));
  writer.Finalize();
}

bool InCompressedBlock(const std::string& field) {
  for (const FieldSpec& spec : SampleFields())
    if (spec.name == field) return IsCompressedBlock(spec.block);
  return false;
}

TEST_CASE("Store: every field round-trips through the shards, compressed or not", "[store]") {
  const StoreCompression compression = GENERATE(StoreCompression::kZstd, StoreCompression::kNone);
  INFO(ToString(compression));
  TempDir dir;
  StoreOptions options = SmallShards();
  options.blocks = {"depths", "vin_features"};
  options.compression = compression;
  BuildStore(dir.File("s"), {0, 1, 2, 3, 4, 5, 6}, 4, options);
  const StoreReader reader(dir.File("s"));
  REQUIRE(reader.records().size() == 7);
  CHECK(reader.manifest()["shards"].size() == 3);
  CHECK(reader.compression() == compression);
  for (int i = 0; i < 7; ++i) {
    const testing::FakeLabeledSnippet fake =
        testing::MakeFakeLabeledSnippet("scene" + std::to_string(i % 4), i);
    const Sample expected = nbv::dataset::MakeSample(
        fake.snippet, fake.labels, fake.camera, {"depths", "vin_features"});
    const LoadedSample loaded = reader.Load(expected.key);
    REQUIRE(loaded.members.size() == expected.members.size());
    for (const auto& [name, bytes] : expected.members) {
      const std::string member = name.substr(expected.key.size() + 1);
      if (member == "meta.json") {
        CHECK(loaded.members.at(member) == bytes);
        continue;
      }
      const std::string field = member.substr(0, member.size() - 4);  // less ".npy"
      INFO(field);
      // The bulky blocks are zstd frames (the zstd tool reads them: util's test), the rest
      // stays plain .npy; either way the bytes come back exact.
      const bool zstd = compression == StoreCompression::kZstd && InCompressedBlock(field);
      CHECK(loaded.members.count(member + ".zst") == (zstd ? 1u : 0u));
      CHECK(loaded.Has(field));
      CHECK(NpyMemberBytes(loaded.members, field, expected.key) == bytes);
    }
    const std::vector<float> xyz = loaded.Values<float>("points_world");
    REQUIRE(xyz.size() == 3 * fake.snippet.num_points());
    CHECK(xyz[3] == fake.snippet.points_world[1].x());
    const std::vector<double> rri = loaded.Values<double>("rri");
    CHECK(rri.back() == fake.labels.candidates.back().rri);
    const std::vector<double> poses = loaded.Values<double>("candidates_T_world_cam");
    CHECK(poses[3] == fake.labels.candidates[0].T_world_cam.translation.x());
    const int64_t candidates = static_cast<int64_t>(fake.labels.candidates.size());
    CHECK(loaded.Array("depths").shape == std::vector<int64_t>{candidates, 6, 8});
    CHECK(loaded.Array("vin_scene_field").shape == std::vector<int64_t>{6, 48, 48, 48});
    CHECK(loaded.Array("vin_semidense_grid").shape == std::vector<int64_t>{candidates, 3, 12, 12});
    const nlohmann::json meta = nlohmann::json::parse(loaded.Meta());
    CHECK(meta["snippet_id"] == i);
    CHECK(meta["candidates"].size() == fake.labels.candidates.size());
  }
  CHECK(VerifyStore(dir.File("s")).empty());
  CHECK_THROWS_AS(reader.Load("nope_000000"), ConfigError);
}

TEST_CASE("Store: byte-identical shards and manifest whatever the arrival order", "[store]") {
  TempDir dir;
  BuildStore(dir.File("a"), {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  BuildStore(dir.File("b"), {9, 3, 7, 1, 0, 8, 2, 6, 4, 5});
  for (const std::string name :
       {"manifest.json", "index.jsonl", "splits/train.txt", "splits/val.txt", "splits/test.txt"}) {
    CHECK(ReadFile(dir.File("a/" + name)) == ReadFile(dir.File("b/" + name)));
  }
  for (const auto& entry : fs::directory_iterator(dir.File("a/shards"))) {
    CHECK(ReadFile(entry.path().string()) ==
          ReadFile(dir.File("b/shards/" + entry.path().filename().string())));
  }
  CHECK_FALSE(fs::exists(dir.File("a/pending")));
}

TEST_CASE("Store: immutable once finalised, resume only with the same options", "[store]") {
  TempDir dir;
  BuildStore(dir.File("s"), {0, 1});
  {
    // Reopening a finished store with the same options succeeds and writes nothing.
    const std::string manifest = ReadFile(dir.File("s/manifest.json"));
    StoreWriter reopened(dir.File("s"), SmallShards());
    CHECK(reopened.finalized());
    CHECK(reopened.Contains("scene0_000000"));
    CHECK_FALSE(reopened.Add(testing::FakeSample("scene0", 0)));
    CHECK_THROWS_WITH(reopened.Add(testing::FakeSample("scene2", 2)),
                      Catch::Contains("finalised store without scene2_000002"));
    CHECK(reopened.Finalize().samples == 2);
    CHECK(ReadFile(dir.File("s/manifest.json")) == manifest);
  }
  StoreOptions other_options = SmallShards();
  other_options.samples_per_shard = 7;
  CHECK_THROWS_WITH(StoreWriter(dir.File("s"), other_options),
                    Catch::Contains("finalised store written with other 'samples_per_shard'"));
  {
    StoreWriter writer(dir.File("open"), SmallShards());
    writer.Add(testing::FakeSample("scene0", 0));
  }
  StoreOptions other = SmallShards();
  other.samples_per_shard = 5;
  CHECK_THROWS_WITH(StoreWriter(dir.File("open"), other), Catch::Contains("samples_per_shard"));
  StoreWriter resumed(dir.File("open"), SmallShards());
  CHECK(resumed.Contains("scene0_000000"));
  CHECK_FALSE(resumed.Add(testing::FakeSample("scene0", 0)));  // no duplicate
  fs::create_directories(dir.File("junk"));
  testing::WriteText(dir.File("junk/file.txt"), "x");
  CHECK_THROWS_WITH(StoreWriter(dir.File("junk"), SmallShards()), Catch::Contains("not a store"));
}

TEST_CASE("Store: a second writer on the same store is refused with the holder's pid", "[store]") {
  TempDir dir;
  StoreWriter first(dir.File("s/"), SmallShards());
  CHECK_THROWS_WITH(StoreWriter(dir.File("s"), SmallShards()),
                    Catch::Contains("in use by another process (pid " + std::to_string(getpid())) &&
                        Catch::Contains("s.lock"));
  CHECK_FALSE(fs::exists(dir.File("s/s.lock")));  // the lock sits beside the store, not in it
}

TEST_CASE("Store: a writer killed between the manifest and the clean-up restarts cleanly",
          "[store]") {
  TempDir dir;
  {
    StoreWriter writer(dir.File("s"), SmallShards());
    for (int i = 0; i < 4; ++i) writer.Add(testing::FakeSample("scene0", i));
  }
  // What a kill right after the manifest leaves: a finalised store with pending/ still there.
  fs::copy(dir.File("s"), dir.File("pending_copy"), fs::copy_options::recursive);
  StoreWriter(dir.File("s"), SmallShards()).Finalize();
  fs::copy(dir.File("pending_copy/pending"), dir.File("s/pending"), fs::copy_options::recursive);
  fs::copy(dir.File("pending_copy/writing.json"), dir.File("s/writing.json"));
  CHECK_FALSE(VerifyStore(dir.File("s")).empty());  // verify reports the leftovers
  const std::string manifest = ReadFile(dir.File("s/manifest.json"));
  StoreWriter restarted(dir.File("s"), SmallShards());
  CHECK(restarted.Finalize().samples == 4);
  CHECK(ReadFile(dir.File("s/manifest.json")) == manifest);
  CHECK_FALSE(fs::exists(dir.File("s/pending")));
  CHECK(VerifyStore(dir.File("s")).empty());
}

TEST_CASE("Store: scene-disjoint splits by default, snippet-level on request", "[store]") {
  TempDir dir;
  std::vector<int> all;
  for (int i = 0; i < 60; ++i) all.push_back(i);
  BuildStore(dir.File("scene"), all, 20);
  const StoreReader reader(dir.File("scene"));
  std::map<std::string, std::set<std::string>> splits_of_scene;
  for (const IndexRecord& record : reader.records())
    splits_of_scene[record.scene_id].insert(record.split);
  CHECK(splits_of_scene.size() == 20);
  std::set<std::string> used;
  for (const auto& [scene, splits] : splits_of_scene) {
    CHECK(splits.size() == 1);
    used.insert(*splits.begin());
  }
  CHECK(used.count("train") == 1);
  CHECK(used.size() >= 2);
  StoreOptions snippet_level = SmallShards();
  snippet_level.split_level = SplitLevel::kSnippet;
  BuildStore(dir.File("snippet"), all, 20, snippet_level);
  const StoreReader leaky(dir.File("snippet"));
  std::map<std::string, std::set<std::string>> leaky_splits;
  for (const IndexRecord& record : leaky.records())
    leaky_splits[record.scene_id].insert(record.split);
  int mixed = 0;
  for (const auto& [scene, splits] : leaky_splits) mixed += splits.size() > 1 ? 1 : 0;
  CHECK(mixed > 0);  // what the scene-level policy prevents
}

TEST_CASE("Store: readers refuse an unknown version or schema", "[store]") {
  TempDir dir;
  BuildStore(dir.File("s"), {0});
  const std::string manifest_path = dir.File("s/manifest.json");
  nlohmann::json manifest = nlohmann::json::parse(ReadFile(manifest_path));
  nlohmann::json newer = manifest;
  newer["version"] = 99;
  WriteFileAtomically(manifest_path, newer.dump());
  CHECK_THROWS_WITH(StoreReader(dir.File("s")),
                    Catch::Contains("version 99") && Catch::Contains("rebuild the store"));
  // Version 5 added an optional block only: a version 4 store reads; version 3 lacks fields.
  nlohmann::json older = manifest;
  older["version"] = 4;
  WriteFileAtomically(manifest_path, older.dump());
  CHECK(StoreReader(dir.File("s")).records().size() == 1);
  older["version"] = 3;
  WriteFileAtomically(manifest_path, older.dump());
  CHECK_THROWS_WITH(StoreReader(dir.File("s")),
                    Catch::Contains("version 3") && Catch::Contains("versions 4 to 6"));
  // Version 6 added compression: a version 5 store has no compression option and reads as none.
  older["version"] = 5;
  older["options"].erase("compression");
  WriteFileAtomically(manifest_path, older.dump());
  CHECK(StoreReader(dir.File("s")).compression() == StoreCompression::kNone);
  older["options"]["compression"] = "lz4";
  WriteFileAtomically(manifest_path, older.dump());
  CHECK_THROWS_WITH(StoreReader(dir.File("s")),
                    Catch::Contains("options.compression") && Catch::Contains("lz4"));
  // Found by fuzz/ (nbv_fuzz_store_manifest): a schema entry without its name escaped as JSON's
  // out_of_range; a manifest of another shape is a ParseError naming it.
  for (const auto& edit : std::vector<std::function<void(nlohmann::json*)>>{
           [](nlohmann::json* m) { (*m)["schema"][0].erase("name"); },
           [](nlohmann::json* m) { (*m)["index_sha256"] = 7; },
           [](nlohmann::json* m) { (*m)["format"] = 1; }}) {
    nlohmann::json broken = manifest;
    edit(&broken);
    WriteFileAtomically(manifest_path, broken.dump());
    CHECK_THROWS_AS(StoreReader(dir.File("s")), ParseError);
    CHECK_THROWS_WITH(StoreReader(dir.File("s")), Catch::Contains("manifest.json"));
  }
  nlohmann::json changed = manifest;
  changed["schema"][0]["dtype"] = "<f8";
  WriteFileAtomically(manifest_path, changed.dump());
  CHECK_THROWS_WITH(StoreReader(dir.File("s")),
                    Catch::Contains("schema.points_world") && Catch::Contains("rebuild"));
  CHECK_FALSE(VerifyStore(dir.File("s")).empty());
}

std::string Problems(const std::string& dir) {
  std::string text;
  for (const StoreProblem& p : VerifyStore(dir))
    text += p.shard + " | " + p.key + " | " + p.message + "\n";
  return text;
}

TEST_CASE(
    "Store: verify reports a flipped byte, a truncated shard, a missing member, a duplicate key",
    "[store]") {
  TempDir dir;
  const auto fresh = [&](const std::string& name) {
    BuildStore(dir.File(name), {0, 1, 2, 3, 4});
    return dir.File(name);
  };
  {
    const std::string s = fresh("flip");
    std::string bytes = ReadFile(s + "/shards/shard-000001.tar");
    bytes[2000] ^= 0x40;
    WriteFileAtomically(s + "/shards/shard-000001.tar", bytes);
    const std::string problems = Problems(s);
    CHECK(problems.find("shard-000001.tar") != std::string::npos);
    CHECK(problems.find("SHA-256") != std::string::npos);
  }
  {
    const std::string s = fresh("cut");
    const std::string bytes = ReadFile(s + "/shards/shard-000000.tar");
    WriteFileAtomically(s + "/shards/shard-000000.tar", bytes.substr(0, bytes.size() / 2));
    const std::string problems = Problems(s);
    CHECK(problems.find("shard-000000.tar") != std::string::npos);
    CHECK(problems.find("truncated") != std::string::npos);
  }
  {
    // A shard rebuilt without one member (hash updated, so only the structure check can see it).
    const std::string s = fresh("missing");
    auto members = ReadTar(s + "/shards/shard-000000.tar");
    const std::string dropped = members[2].first;
    members.erase(members.begin() + 2);
    WriteTar(s + "/shards/shard-000000.tar", members);
    nlohmann::json manifest = nlohmann::json::parse(ReadFile(s + "/manifest.json"));
    manifest["shards"][0]["sha256"] = Sha256OfFile(s + "/shards/shard-000000.tar");
    WriteFileAtomically(s + "/manifest.json", manifest.dump());
    const std::string problems = Problems(s);
    CHECK(problems.find("missing member " + dropped) != std::string::npos);
  }
  {
    // The same sample placed in two shards.
    const std::string s = fresh("duplicate");
    auto first = ReadTar(s + "/shards/shard-000000.tar");
    auto second = ReadTar(s + "/shards/shard-000001.tar");
    for (const auto& member : first) {
      if (member.first.rfind("scene0_000000.", 0) == 0) second.push_back(member);
    }
    WriteTar(s + "/shards/shard-000001.tar", second);
    const std::string problems = Problems(s);
    CHECK(problems.find("scene0_000000") != std::string::npos);
    CHECK(problems.find("two shards") != std::string::npos);
  }
  CHECK(Problems(fresh("clean")).empty());
}

TEST_CASE("Store: verify decompresses every zstd member and knows which form each block takes",
          "[store]") {
  TempDir dir;
  StoreOptions options = SmallShards();
  options.blocks = {"vin_features"};
  const auto fresh = [&](const std::string& name) {
    BuildStore(dir.File(name), {0, 1, 2}, 4, options);
    return dir.File(name);
  };
  CHECK(Problems(fresh("clean")).empty());
  const auto rewrite_first_shard = [](const std::string& s, const auto& edit) {
    auto members = ReadTar(s + "/shards/shard-000000.tar");
    for (auto& member : members) edit(&member);
    WriteTar(s + "/shards/shard-000000.tar", members);
  };
  {
    // A frame's payload garbled: reported with the member, not thrown, and not a crash.
    const std::string s = fresh("garbled");
    rewrite_first_shard(s, [](std::pair<std::string, std::string>* member) {
      if (member->first == "scene0_000000.vin_scene_field.npy.zst")
        member->second = member->second.substr(0, member->second.size() / 2);
    });
    const std::string problems = Problems(s);
    INFO(problems);
    CHECK(problems.find("scene0_000000.vin_scene_field.npy.zst") != std::string::npos);
    CHECK(problems.find("corrupt zstd frame") != std::string::npos);
  }
  {
    // A member in the other form than the manifest's compression says.
    const std::string s = fresh("plain");
    rewrite_first_shard(s, [](std::pair<std::string, std::string>* member) {
      if (member->first == "scene0_000000.vin_voxel_valid.npy.zst") {
        member->first = "scene0_000000.vin_voxel_valid.npy";
        member->second = ZstdDecompress(member->second, "test", 1 << 20);
      }
    });
    const std::string problems = Problems(s);
    INFO(problems);
    CHECK(problems.find("scene0_000000.vin_voxel_valid.npy: the store's compression (zstd)") !=
          std::string::npos);
  }
}

TEST_CASE("Store: a reader returns the stored bytes or refuses, whatever byte of a shard flipped",
          "[store]") {
  TempDir dir;
  const std::string s = dir.File("s");
  BuildStore(s, {0, 1, 2, 3, 4});
  std::vector<LoadedSample> originals;
  {
    const StoreReader reader(s);
    for (size_t i = 0; i < reader.records().size(); ++i) originals.push_back(reader.Load(i));
  }
  const std::string shard_path = s + "/shards/shard-000000.tar";
  const std::string shard = ReadFile(shard_path);
  // Every 97th byte (headers, member data and padding alike) plus the first byte of each member.
  std::vector<size_t> positions;
  for (size_t at = 0; at < shard.size(); at += 97) positions.push_back(at);
  for (const auto& [field, range] : originals[0].record.members)
    positions.push_back(static_cast<size_t>(range.offset));
  int refused = 0;
  for (const size_t at : positions) {
    std::string bytes = shard;
    bytes[at] ^= 0x20;
    WriteFileAtomically(shard_path, bytes);
    INFO("byte " << at);
    CHECK_FALSE(VerifyStore(s).empty());
    const StoreReader reader(s);
    for (size_t i = 0; i < reader.records().size(); ++i) {
      std::map<std::string, std::string> loaded;
      try {
        loaded = reader.Load(i).members;
      } catch (const ParseError& error) {
        ++refused;
        CHECK_THAT(error.what(),
                   Catch::Contains("shard-000000.tar") && Catch::Contains(reader.records()[i].key));
        continue;
      }
      CHECK(loaded == originals[i].members);
    }
  }
  CHECK(refused > 0);
}

TEST_CASE("Store: edits of the index, the split lists or the manifest's counts are refused",
          "[store]") {
  TempDir dir;
  const auto fresh = [&](const std::string& name) {
    BuildStore(dir.File(name), {0, 1, 2, 3, 4, 5, 6, 7});
    return dir.File(name);
  };
  {
    // A member's size made huge: refused before anything is allocated.
    const std::string s = fresh("index");
    std::string index = ReadFile(s + "/index.jsonl");
    index.replace(
        index.find("\"rri.npy\":["), std::string("\"rri.npy\":[").size(), "\"rri.npy\":[9");
    WriteFileAtomically(s + "/index.jsonl", index);
    CHECK_THROWS_WITH(StoreReader(s), Catch::Contains("index.jsonl") && Catch::Contains("SHA-256"));
    nlohmann::json manifest = nlohmann::json::parse(ReadFile(s + "/manifest.json"));
    manifest["index_sha256"] = Sha256OfFile(s + "/index.jsonl");  // the chain re-rooted by hand
    WriteFileAtomically(s + "/manifest.json", manifest.dump());
    CHECK_FALSE(VerifyStore(s).empty());
    CHECK_THROWS_WITH(StoreReader(s).Load(0), Catch::Contains("lie outside the shard"));
  }
  {
    // Found by the store_manifest fuzzer: a version of 6.7e98 was cast to int (undefined); the
    // index's integers are read the same way.
    const std::string s = fresh("floats");
    nlohmann::json manifest = nlohmann::json::parse(ReadFile(s + "/manifest.json"));
    const nlohmann::json good = manifest;
    manifest["version"] = 6.7e98;
    WriteFileAtomically(s + "/manifest.json", manifest.dump());
    CHECK_THROWS_WITH(StoreReader(s),
                      Catch::Contains("manifest.json") && Catch::Contains("version") &&
                          Catch::Contains("expected an integer"));
    std::string index = ReadFile(s + "/index.jsonl");
    const size_t at = index.find("\"snippet_id\":");
    index.insert(at + std::string("\"snippet_id\":").size(), "1e300,\"x\":");
    WriteFileAtomically(s + "/index.jsonl", index);
    manifest = good;
    manifest["index_sha256"] = Sha256OfFile(s + "/index.jsonl");
    WriteFileAtomically(s + "/manifest.json", manifest.dump());
    CHECK_THROWS_WITH(StoreReader(s),
                      Catch::Contains("index.jsonl:1") && Catch::Contains("snippet_id") &&
                          Catch::Contains("expected an integer"));
  }
  {
    const std::string s = fresh("split");
    const nlohmann::json manifest = nlohmann::json::parse(ReadFile(s + "/manifest.json"));
    std::string train = ReadFile(s + "/splits/train.txt");
    REQUIRE(!train.empty());
    WriteFileAtomically(s + "/splits/train.txt", train + "scene9_000009\n");
    CHECK_THAT(Problems(s), Catch::Contains("splits/train.txt does not match its SHA-256"));
    CHECK_THAT(Problems(s), Catch::Contains("does not list the index's train keys"));
    WriteFileAtomically(s + "/splits/train.txt", train.substr(train.find('\n') + 1));
    CHECK_THAT(Problems(s), Catch::Contains("splits/train.txt"));
  }
  {
    const std::string s = fresh("counts");
    nlohmann::json manifest = nlohmann::json::parse(ReadFile(s + "/manifest.json"));
    manifest["splits"]["train"] = manifest["splits"]["train"].get<int>() + 1;
    manifest["samples"] = 9;
    WriteFileAtomically(s + "/manifest.json", manifest.dump());
    const std::string problems = Problems(s);
    CHECK_THAT(problems, Catch::Contains("train samples, the index"));
    CHECK_THAT(problems, Catch::Contains("the manifest counts 9 samples, the index 8"));
  }
  CHECK(Problems(fresh("clean")).empty());
}

TEST_CASE(
    "Store: samples of one scene id labeled on two meshes are refused, and verify checks "
    "each sample's mesh",
    "[store]") {
  TempDir dir;
  testing::FakeLabeledSnippet other = testing::MakeFakeLabeledSnippet("scene0", 1);
  other.labels.mesh_sha256 = Sha256Hex("another mesh");
  const Sample other_sample = dataset::MakeSample(other.snippet, other.labels, other.camera, {});
  {
    StoreWriter writer(dir.File("two"), SmallShards());
    writer.Add(testing::FakeSample("scene0", 0));
    CHECK(writer.SceneMeshSha256("scene0") == Sha256Hex("mesh of scene scene0"));
    CHECK(writer.SceneMeshSha256("scene") == "");  // a prefix of the id is another scene
    // Refused when it is added, nothing written.
    CHECK_THROWS_WITH(writer.Add(other_sample),
                      Catch::Contains("scene 'scene0': scene0_000001 was labeled on the mesh") &&
                          Catch::Contains("two scenes share this id"));
    CHECK_FALSE(writer.Contains("scene0_000001"));
    // A key the store holds already, from the other scene: refused too, not taken as stored.
    testing::FakeLabeledSnippet twin = testing::MakeFakeLabeledSnippet("scene0", 0);
    twin.labels.mesh_sha256 = Sha256Hex("another mesh");
    CHECK_THROWS_WITH(writer.Add(dataset::MakeSample(twin.snippet, twin.labels, twin.camera, {})),
                      Catch::Contains("two scenes share this id"));
    CHECK_THROWS_WITH(writer.CheckSceneMesh("scene0", Sha256Hex("another mesh"), "the newcomer"),
                      Catch::Contains("the newcomer was labeled on the mesh"));
  }
  {  // ... and found after a restart, from the pending sample on disk.
    StoreWriter writer(dir.File("two"), SmallShards());
    CHECK_THROWS_WITH(writer.Add(other_sample), Catch::Contains("two scenes share this id"));
  }
  // A pending sample of the other mesh that an older writer let in: Finalize refuses the store.
  std::vector<std::pair<std::string, std::string>> members(other_sample.members.begin(),
                                                           other_sample.members.end());
  WriteTar(dir.File("two/pending/scene0_000001.tar"), members);
  {
    StoreWriter writer(dir.File("two"), SmallShards());
    CHECK_THROWS_WITH(
        writer.Finalize(),
        Catch::Contains("scene 'scene0' has samples labeled on two different meshes") &&
            Catch::Contains("scene0_000001"));
  }
  CHECK_FALSE(fs::exists(dir.File("two/manifest.json")));
  BuildStore(dir.File("one"), {0, 1, 2, 3});
  nlohmann::json manifest = nlohmann::json::parse(ReadFile(dir.File("one/manifest.json")));
  REQUIRE(manifest["scene_mesh_sha256"]["scene1"] == Sha256Hex("mesh of scene scene1"));
  manifest["scene_mesh_sha256"]["scene1"] = Sha256Hex("another mesh");
  WriteFileAtomically(dir.File("one/manifest.json"), manifest.dump());
  CHECK_THAT(Problems(dir.File("one")),
             Catch::Contains("scene1_000001 | labeled on a mesh other than the manifest's"));
}

}  // namespace
}  // namespace nbv::store

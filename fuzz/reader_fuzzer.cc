// SPDX-License-Identifier: Apache-2.0
// libFuzzer harnesses of the readers of outside data (docs/fuzzing.md). One source, one target per
// reader: NBV_FUZZ_READER names it. Each input is read the way the tools read it: as a file with
// the extension the reader expects, or as bytes for a parser of members. A reader may refuse an
// input (ParseError, ConfigError, SystemError); anything else escaping it, a crash, a leak, a hang
// or undefined behaviour (the build adds ASan and UBSan) is a finding.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "aria/calibration.h"
#include "aria/semidense.h"
#include "aria/trajectory.h"
#include "geometry/ply_io.h"
#include "store/store_reader.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/npy.h"
#include "util/parameters.h"
#include "util/pth.h"
#include "util/sha256.h"
#include "util/tar_io.h"

namespace {

// Where inputs are written: in memory (/dev/shm) where there is one, as a disk's write-back would
// cost more than the reader; removed when the harness exits. A plain array, so that the exit
// handler never sees a destroyed string.
char g_input_directory[64];

const char* InputDirectory() {
  if (g_input_directory[0] == '\0') {
    struct stat shm {};
    std::snprintf(g_input_directory,
                  sizeof(g_input_directory),
                  "%s/nbv_fuzz_XXXXXX",
                  stat("/dev/shm", &shm) == 0 && S_ISDIR(shm.st_mode) ? "/dev/shm" : "/tmp");
    if (mkdtemp(g_input_directory) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(g_input_directory, ignored);
    });
  }
  return g_input_directory;
}

// The input as a file "<dir>/input<suffix>" (the readers take paths, as on disk).
std::string WriteInput(const uint8_t* data, size_t size, const std::string& suffix) {
  const std::string directory = InputDirectory();
  const std::string path = directory + "/input" + suffix;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr || std::fwrite(data, 1, size, file) != size || std::fclose(file) != 0)
    std::abort();
  return path;
}

// A store directory whose manifest is the input, with an empty index (the seed's index_sha256 is
// the empty file's, so mutations reach the schema and options checks).
void OpenStore(const std::string& manifest_path) {
  const std::string store = manifest_path + ".store";
  mkdir(store.c_str(), 0755);
  if (std::rename(manifest_path.c_str(), (store + "/manifest.json").c_str()) != 0) std::abort();
  std::FILE* index = std::fopen((store + "/index.jsonl").c_str(), "wb");
  if (index == nullptr || std::fclose(index) != 0) std::abort();
  nbv::store::StoreReader reader(store);
}

// A store whose index.jsonl is the input, under the seed manifest of the store_manifest corpus
// with index_sha256 set to the input's (the hash is checked before the index is parsed, so a
// mutated index would otherwise never get past it).
void OpenStoreIndex(const std::string& index_path) {
  static const nlohmann::json manifest = nlohmann::json::parse(
      nbv::ReadFile(std::string(NBV_SOURCE_DIR) + "/fuzz/corpus/store_manifest/minimal.json"));
  const std::string store = index_path + ".store";
  mkdir(store.c_str(), 0755);
  nlohmann::json copy = manifest;
  copy["index_sha256"] = nbv::Sha256OfFile(index_path);
  std::FILE* file = std::fopen((store + "/manifest.json").c_str(), "wb");
  const std::string text = copy.dump();
  if (file == nullptr || std::fwrite(text.data(), 1, text.size(), file) != text.size() ||
      std::fclose(file) != 0)
    std::abort();
  if (std::rename(index_path.c_str(), (store + "/index.jsonl").c_str()) != 0) std::abort();
  nbv::store::StoreReader reader(store);
}

void ReadYaml(const std::string& path) {
  double ratio = 0.5;
  int count = 3;
  bool flag = false;
  std::string text = "a";
  nbv::ParameterSet parameters;
  parameters.Add("mesh.keep_ratio", &ratio, "a double");
  parameters.Add("candidates.num_candidates", &count, "an int");
  parameters.Add("render.enabled", &flag, "a bool");
  parameters.Add("store.split_level", &text, "a string");
  parameters.LoadYaml(path);
}

// Each reader as the tools call it: on the input written as a file with the reader's extension,
// or, for a parser of bytes already in memory (store members), on the bytes.
struct Harness {
  const char* name;
  const char* suffix;
  void (*read)(const std::string& path);
  void (*parse)(const std::string& bytes) = nullptr;
};
const Harness kHarnesses[] = {
    {"ply", ".ply", [](const std::string& p) { nbv::geometry::ReadPly(p); }},
    {"trajectory_csv", ".csv", [](const std::string& p) { nbv::aria::ReadTrajectoryCsv(p); }},
    {"points_csv", ".csv", [](const std::string& p) { nbv::aria::ReadSemidensePoints(p); }},
    {"points_csv_gz", ".csv.gz", [](const std::string& p) { nbv::aria::ReadSemidensePoints(p); }},
    {"observations_csv",
     ".csv",
     [](const std::string& p) { nbv::aria::ReadSemidenseObservations(p); }},
    {"calibration_json", ".json", [](const std::string& p) { nbv::aria::ReadCalibrationJson(p); }},
    {"calibration_jsonl",
     ".jsonl",
     [](const std::string& p) { nbv::aria::ReadOnlineCalibrationJsonl(p); }},
    {"npy", ".npy", nullptr, [](const std::string& b) { nbv::ParseNpy(b, "input.npy"); }},
    // A compressed store member as LoadedSample::Array reads it (a frame, then the .npy in it).
    {"npy_zst",
     ".npy.zst",
     nullptr,
     [](const std::string& b) {
       nbv::store::LoadedSample sample;
       sample.members["field.npy.zst"] = b;
       sample.Array("field");
     }},
    {"pth", ".pth", nullptr, [](const std::string& b) { nbv::ParsePth(b, "input.pth"); }},
    {"tar", ".tar", [](const std::string& p) { nbv::ReadTar(p); }},
    {"store_manifest", ".json", OpenStore},
    {"store_index", ".jsonl", OpenStoreIndex},
    {"yaml", ".yaml", ReadYaml},
};

const Harness& Selected() {
  static const Harness* selected = [] {
    for (const Harness& harness : kHarnesses) {
      if (std::string(harness.name) == NBV_FUZZ_READER) return &harness;
    }
    std::fprintf(stderr, "unknown NBV_FUZZ_READER %s\n", NBV_FUZZ_READER);
    std::abort();
  }();
  return *selected;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const Harness& harness = Selected();
    if (harness.parse != nullptr) {
      harness.parse(std::string(reinterpret_cast<const char*>(data), size));
    } else {
      harness.read(WriteInput(data, size, harness.suffix));
    }
  } catch (const nbv::ParseError&) {
  } catch (const nbv::ConfigError&) {
  } catch (const nbv::SystemError&) {
  }
  return 0;
}

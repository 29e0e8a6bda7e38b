// SPDX-License-Identifier: Apache-2.0
// libFuzzer harnesses of the readers of outside data (docs/fuzzing.md). One source, one target per
// reader: NBV_FUZZ_READER names it. Each input is written to a file with the extension the reader
// expects and read the way the tools read it. A reader may refuse an input (ParseError,
// ConfigError, SystemError); anything else escaping it, a crash, a leak, a hang or undefined
// behaviour (the build adds ASan and UBSan) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "aria/calibration.h"
#include "aria/semidense.h"
#include "aria/trajectory.h"
#include "geometry/ply_io.h"
#include "store/tar_io.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/npy.h"
#include "util/parameters.h"

namespace {

// The input as a file "<dir>/input<suffix>" (the readers take paths, as on disk).
std::string WriteInput(const uint8_t* data, size_t size, const std::string& suffix) {
  static const std::string directory = [] {
    char pattern[] = "/tmp/nbv_fuzz_XXXXXX";
    const char* made = mkdtemp(pattern);
    if (made == nullptr) std::abort();
    return std::string(made);
  }();
  const std::string path = directory + "/input" + suffix;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr || std::fwrite(data, 1, size, file) != size || std::fclose(file) != 0)
    std::abort();
  return path;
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

void Read(const uint8_t* data, size_t size) {
  const std::string reader = NBV_FUZZ_READER;
  if (reader == "ply") {
    nbv::geometry::ReadPly(WriteInput(data, size, ".ply"));
  } else if (reader == "trajectory_csv") {
    nbv::aria::ReadTrajectoryCsv(WriteInput(data, size, ".csv"));
  } else if (reader == "points_csv") {
    nbv::aria::ReadSemidensePoints(WriteInput(data, size, ".csv"));
  } else if (reader == "points_csv_gz") {
    nbv::aria::ReadSemidensePoints(WriteInput(data, size, ".csv.gz"));
  } else if (reader == "observations_csv") {
    nbv::aria::ReadSemidenseObservations(WriteInput(data, size, ".csv"));
  } else if (reader == "calibration_json") {
    nbv::aria::ReadCalibrationJson(WriteInput(data, size, ".json"));
  } else if (reader == "calibration_jsonl") {
    nbv::aria::ReadOnlineCalibrationJsonl(WriteInput(data, size, ".jsonl"));
  } else if (reader == "npy") {
    nbv::ParseNpy(std::string(reinterpret_cast<const char*>(data), size), "input.npy");
  } else if (reader == "tar") {
    nbv::store::ReadTar(WriteInput(data, size, ".tar"));
  } else if (reader == "yaml") {
    ReadYaml(WriteInput(data, size, ".yaml"));
  } else {
    std::fprintf(stderr, "unknown NBV_FUZZ_READER %s\n", reader.c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    Read(data, size);
  } catch (const nbv::ParseError&) {
  } catch (const nbv::ConfigError&) {
  } catch (const nbv::SystemError&) {
  }
  return 0;
}

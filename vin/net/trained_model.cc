// SPDX-License-Identifier: Apache-2.0
#include "vin/net/trained_model.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/sha256.h"
#include "util/temporary_directory.h"

namespace nbv::vin {

namespace fs = std::filesystem;

namespace {

// The files of a run that inference reads, and the training log kept beside them.
constexpr const char* kRunFiles[] = {"model.pt", "bin_values.pt", "bins.json", "config.json"};
constexpr char kRunLog[] = "metrics.jsonl";

bool IsEnsemble(const std::string& dir) { return fs::exists(fs::path(dir) / kEnsembleFile); }

// The last component of `dir`, also when it is given with a trailing slash.
std::string DirectoryName(const std::string& dir) {
  const fs::path path = fs::path(dir).lexically_normal();
  return (path.has_filename() ? path : path.parent_path()).filename().string();
}

// The same classes and edges up to rounding: runs fitted on one split in another summation order
// (a store rewritten in another format) differ in the last digits only.
bool SameBinEdges(const oracle::RriBinner& a, const oracle::RriBinner& b) {
  if (a.num_classes != b.num_classes || a.edges.size() != b.edges.size()) return false;
  for (size_t i = 0; i < a.edges.size(); ++i) {
    if (!(std::abs(a.edges[i] - b.edges[i]) <= 1e-9 * std::max(std::abs(a.edges[i]), 1e-12)))
      return false;
  }
  return true;
}

// TrainedModel::id() of `dir`, whose member runs (model.pt files) are `member_dirs`.
std::string ModelId(const std::string& dir,
                    const std::vector<std::string>& member_dirs,
                    bool ensemble) {
  if (!ensemble) return DirectoryName(dir) + "@" + Sha256OfFile(dir + "/model.pt").substr(0, 12);
  std::string digests;
  for (const std::string& member : member_dirs) digests += Sha256OfFile(member + "/model.pt");
  return DirectoryName(dir) + "@" + Sha256Hex(digests).substr(0, 12);
}

}  // namespace

std::vector<std::string> MemberRunDirs(const std::string& dir) {
  if (!IsEnsemble(dir)) return {dir};
  const std::string path = (fs::path(dir) / kEnsembleFile).string();
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(path, error.what());
  }
  if (!json.is_object() || !json.contains("members") || !json["members"].is_array())
    throw ParseError(path, 0, "members", "expected an array of member run directories");
  const nlohmann::json& members = json["members"];
  if (members.empty() || members.size() > static_cast<size_t>(kMaxEnsembleMembers)) {
    throw ParseError(path,
                     0,
                     "members",
                     std::to_string(members.size()) + " members; expected 1 to " +
                         std::to_string(kMaxEnsembleMembers));
  }
  std::vector<std::string> dirs;
  std::set<fs::path> seen;
  for (size_t i = 0; i < members.size(); ++i) {
    const std::string field = "members[" + std::to_string(i) + "]";
    if (!members[i].is_string() || members[i].get<std::string>().empty())
      throw ParseError(path, 0, field, "expected a run directory (relative to " + dir + ")");
    const fs::path member = (fs::path(dir) / members[i].get<std::string>()).lexically_normal();
    if (!seen.insert(fs::weakly_canonical(member)).second)
      throw ParseError(path, 0, field, member.string() + " is listed twice");
    if (IsEnsemble(member.string()))
      throw ParseError(path, 0, field, member.string() + " is an ensemble itself; list its runs");
    dirs.push_back(member.string());
  }
  return dirs;
}

RunShape ModelShape(const std::string& dir) {
  const std::string config = MemberRunDirs(dir).front() + "/config.json";
  return RunShape::FromConfig(ReadFile(config), config);
}

TrainedModel::TrainedModel(const std::string& dir) {
  const std::vector<std::string> dirs = MemberRunDirs(dir);
  for (const std::string& member : dirs) {
    members_.push_back(LoadTrainedRun(member));
    const TrainedRun& first = members_.front();
    const TrainedRun& run = members_.back();
    if (run.shape.ToJson() != first.shape.ToJson()) {
      throw ConfigError(dir + ": member " + member + " has another network shape than " +
                        dirs.front() + " (config.json \"shape\"): " + run.shape.ToJson() +
                        " against " + first.shape.ToJson());
    }
    if (!SameBinEdges(run.bins, first.bins)) {
      throw ConfigError(dir + ": member " + member + " has other bin edges than " + dirs.front() +
                        " (bins.json): train the members on the same store and split");
    }
  }
  id_ = ModelId(dir, dirs, IsEnsemble(dir));
}

Prediction TrainedModel::Predict(const VinInputs& inputs) {
  Prediction sum;
  for (TrainedRun& member : members_) {
    const VinOutputs out = member.model->forward(inputs);
    const torch::Tensor rri = member.bin_values->ExpectedRri(out.probabilities);
    if (!sum.probabilities.defined()) {
      sum = {out.probabilities, out.expected_normalized, rri};
      continue;
    }
    sum.probabilities = sum.probabilities + out.probabilities;
    sum.expected_normalized = sum.expected_normalized + out.expected_normalized;
    sum.expected_rri = sum.expected_rri + rri;
  }
  if (members_.size() == 1) return sum;  // a run's own outputs, bit for bit
  const double n = static_cast<double>(members_.size());
  return {sum.probabilities / n, sum.expected_normalized / n, sum.expected_rri / n};
}

std::string WriteEnsemble(const std::vector<std::string>& runs, const std::string& out_dir) {
  if (runs.size() < 2 || runs.size() > static_cast<size_t>(kMaxEnsembleMembers)) {
    throw ConfigError("an ensemble needs 2 to " + std::to_string(kMaxEnsembleMembers) +
                      " runs, got " + std::to_string(runs.size()));
  }
  const fs::path target = fs::absolute(out_dir).lexically_normal();
  if (fs::exists(target))
    throw ConfigError(target.string() + " exists already; not overwriting it");
  const fs::path temporary_path =
      target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  fs::remove_all(temporary_path);
  TemporaryDirectory temporary(temporary_path);
  nlohmann::json members = nlohmann::json::array();
  std::set<fs::path> seen;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (!fs::is_directory(runs[i])) throw ConfigError(runs[i] + ": no such run directory");
    if (!seen.insert(fs::canonical(runs[i])).second)
      throw ConfigError(runs[i] + " is given twice; an ensemble's members are different runs");
    if (IsEnsemble(runs[i]))
      throw ConfigError(runs[i] + " is an ensemble; give its member runs instead");
    const std::string name =
        "members/" + std::to_string(i) + "-" + fs::canonical(runs[i]).filename().string();
    const fs::path member = temporary.path() / name;
    fs::create_directories(member);
    for (const char* file : kRunFiles) {
      const fs::path source = fs::path(runs[i]) / file;
      if (!fs::is_regular_file(source))
        throw ConfigError(source.string() + ": missing (a run of nbv_vin train has it)");
      fs::copy_file(source, member / file);
    }
    if (fs::is_regular_file(fs::path(runs[i]) / kRunLog))
      fs::copy_file(fs::path(runs[i]) / kRunLog, member / kRunLog);
    members.push_back(name);
  }
  WriteFileAtomically((temporary.path() / kEnsembleFile).string(),
                      nlohmann::json{{"members", members}}.dump(2) + "\n");
  try {
    TrainedModel{temporary.path().string()};  // refuses members that do not belong together
  } catch (const std::exception& error) {
    std::string names;
    for (const std::string& run : runs) names += (names.empty() ? "" : ", ") + run;
    throw ConfigError("cannot make an ensemble of " + names + ": " + error.what());
  }
  fs::rename(temporary.path(), target);
  temporary.Release();
  return ModelId(target.string(), runs, true);  // the copies have the runs' bytes
}

}  // namespace nbv::vin

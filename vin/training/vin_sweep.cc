// SPDX-License-Identifier: Apache-2.0
#include "vin/training/vin_sweep.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/parameters.h"
#include "util/random.h"
#include "util/yaml_file.h"
#include "viz/charts.h"

namespace nbv::vin {
namespace {

namespace fs = std::filesystem;

// A grid larger than this is a typo, not a sweep a 2-core machine runs.
constexpr size_t kMaxCombinations = 100000;

std::string Where(const std::string& path, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1);
}

// The base configuration as its parameter values (what a resumed sweep must match).
nlohmann::json OptionValues(TrainOptions options) {
  ParameterSet parameters;
  RegisterTrainOptions(&options, &parameters);
  nlohmann::json values = nlohmann::json::object();
  for (const auto& [key, value] : parameters.Values()) values[key] = value;
  return values;
}

TrainOptions TrialOptions(const TrainOptions& base, const std::vector<std::string>& assignment) {
  TrainOptions options = base;
  ParameterSet parameters;
  RegisterTrainOptions(&options, &parameters);
  for (const std::string& a : assignment) parameters.Set(a);
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  return options;
}

std::string TrialName(int trial) {
  char name[32];
  std::snprintf(name, sizeof(name), "trial-%03d", trial);
  return name;
}

std::string Joined(const std::vector<std::string>& assignment) {
  std::string text;
  for (const std::string& a : assignment) text += (text.empty() ? "" : ", ") + a;
  return text;
}

nlohmann::json ToJson(const TrialResult& r) {
  return {{"trial", r.trial},
          {"assignment", r.assignment},
          {"epochs", r.epochs},
          {"best_epoch", r.best_epoch},
          {"val_loss", r.val_loss},
          {"val_spearman", r.val_spearman},
          {"val_top3", r.val_top3},
          {"seconds", r.seconds}};
}

TrialResult FromJson(const nlohmann::json& j, const std::string& path) {
  try {
    TrialResult r;
    r.trial = j.at("trial").get<int>();
    r.assignment = j.at("assignment").get<std::vector<std::string>>();
    r.epochs = j.at("epochs").get<int>();
    r.best_epoch = j.at("best_epoch").get<int>();
    r.val_loss = j.at("val_loss").get<double>();
    r.val_spearman = j.at("val_spearman").get<double>();
    r.val_top3 = j.at("val_top3").get<double>();
    r.seconds = j.at("seconds").get<double>();
    return r;
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(path, std::string("not a trial result: ") + error.what());
  }
}

}  // namespace

SweepSpace ReadSweepSpace(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap()) throw ConfigError(path + ": expected a mapping (method, parameters, ...)");
  SweepSpace space;
  bool has_trials = false;
  for (const auto& entry : root) {
    const std::string field = entry.first.as<std::string>();
    const YAML::Node& value = entry.second;
    const std::string where = Where(path, value) + ": " + field;
    try {
      if (field == "method") {
        const std::string method = value.as<std::string>();
        if (method != "grid" && method != "random")
          throw ConfigError(where + ": '" + method + "' is not grid or random");
        space.method = method == "grid" ? SweepSpace::Method::kGrid : SweepSpace::Method::kRandom;
      } else if (field == "trials") {
        space.trials = value.as<int>();
        has_trials = true;
        if (space.trials < 1) throw ConfigError(where + ": expected >= 1");
      } else if (field == "seed") {
        space.seed = value.as<uint64_t>();
      } else if (field == "parameters") {
        if (!value.IsMap()) throw ConfigError(where + ": expected a mapping of key: [values]");
        for (const auto& parameter : value) {
          const std::string key = parameter.first.as<std::string>();
          const YAML::Node& values = parameter.second;
          std::vector<std::string> choices;
          if (values.IsScalar()) {
            choices.push_back(values.Scalar());
          } else if (values.IsSequence() && values.size() > 0) {
            for (const YAML::Node& v : values) {
              if (!v.IsScalar())
                throw ConfigError(Where(path, v) + ": parameters." + key + ": values are scalars");
              choices.push_back(v.Scalar());
            }
          } else {
            throw ConfigError(Where(path, values) + ": parameters." + key +
                              ": expected a non-empty list of values");
          }
          space.parameters.emplace_back(key, choices);
        }
      } else {
        throw ConfigError(where + ": unknown field (method, trials, seed, parameters)");
      }
    } catch (const YAML::Exception&) {
      throw ConfigError(where + ": not a valid value");
    }
  }
  if (space.parameters.empty()) throw ConfigError(path + ": no parameters to sweep");
  if (space.method == SweepSpace::Method::kRandom && !has_trials)
    throw ConfigError(path + ": method random needs trials (how many combinations)");
  if (space.method == SweepSpace::Method::kGrid && has_trials)
    throw ConfigError(path + ": trials is for method random (a grid runs every combination)");
  return space;
}

std::vector<std::vector<std::string>> SweepTrials(const SweepSpace& space) {
  size_t combinations = 1;
  for (const auto& [key, values] : space.parameters) {
    combinations *= values.size();
    if (combinations > kMaxCombinations)
      throw ConfigError("the sweep has more than " + std::to_string(kMaxCombinations) +
                        " combinations");
  }
  std::vector<std::vector<std::string>> trials;
  for (size_t index = 0; index < combinations; ++index) {
    std::vector<std::string> assignment(space.parameters.size());
    size_t rest = index;
    for (size_t k = space.parameters.size(); k-- > 0;) {  // the last key varies fastest
      const auto& [key, values] = space.parameters[k];
      assignment[k] = key + "=" + values[rest % values.size()];
      rest /= values.size();
    }
    trials.push_back(assignment);
  }
  if (space.method == SweepSpace::Method::kRandom) {
    Rng(space.seed).Shuffle(&trials);
    trials.resize(std::min(trials.size(), static_cast<size_t>(space.trials)));
  }
  return trials;
}

std::vector<TrialResult> RunSweep(const store::StoreReader& reader,
                                  const TrainOptions& base,
                                  const SweepSpace& space,
                                  const std::string& out_dir,
                                  const SweepCallbacks& callbacks) {
  const std::vector<std::vector<std::string>> trials = SweepTrials(space);
  std::vector<TrainOptions> options;
  for (const std::vector<std::string>& assignment : trials) {
    try {
      options.push_back(TrialOptions(base, assignment));
    } catch (const ConfigError& error) {
      throw ConfigError("trial " + std::to_string(options.size()) + " (" + Joined(assignment) +
                        "): " + error.what());
    }
  }
  fs::create_directories(out_dir);
  const std::string sweep_path = out_dir + "/sweep.json";
  const nlohmann::json sweep{{"trials", trials}, {"base", OptionValues(base)}};
  if (fs::exists(sweep_path)) {
    const nlohmann::json existing = nlohmann::json::parse(ReadFile(sweep_path), nullptr, false);
    if (existing != sweep) {
      throw ConfigError(sweep_path +
                        ": this directory holds a sweep of another space or base configuration; "
                        "resume it with the same ones or choose a new --out");
    }
  } else {
    WriteFileAtomically(sweep_path, sweep.dump(2) + "\n");
  }

  std::vector<TrialResult> results;
  for (size_t t = 0; t < trials.size(); ++t) {
    const std::string trial_dir = out_dir + "/" + TrialName(static_cast<int>(t));
    const std::string result_path = trial_dir + "/result.json";
    const bool done = fs::exists(result_path);
    if (callbacks.on_trial)
      callbacks.on_trial(static_cast<int>(t), static_cast<int>(trials.size()), trials[t], done);
    if (done) {
      results.push_back(
          FromJson(nlohmann::json::parse(ReadFile(result_path), nullptr, false), result_path));
      if (results.back().trial != static_cast<int>(t) || results.back().assignment != trials[t])
        throw ParseError(result_path, "the result of another trial (edited?)");
      continue;
    }
    fs::remove_all(trial_dir + "/run");  // a trial killed mid-training starts over
    const std::vector<EpochMetrics> history =
        Train(reader, options[t], trial_dir + "/run", callbacks.train);
    const auto best = std::min_element(
        history.begin(), history.end(), [](const EpochMetrics& a, const EpochMetrics& b) {
          return a.val_loss < b.val_loss;
        });
    TrialResult result;
    result.trial = static_cast<int>(t);
    result.assignment = trials[t];
    result.epochs = static_cast<int>(history.size());
    result.best_epoch = best->epoch;
    result.val_loss = best->val_loss;
    result.val_spearman = best->val_spearman;
    result.val_top3 = best->val_top3;
    for (const EpochMetrics& m : history) result.seconds += m.seconds;
    WriteFileAtomically(result_path, ToJson(result).dump(2) + "\n");
    results.push_back(result);
  }

  std::stable_sort(results.begin(), results.end(), [](const TrialResult& a, const TrialResult& b) {
    return a.val_spearman > b.val_spearman;
  });
  std::string lines;
  std::string table =
      "| rank | trial | parameters | best epoch | val Spearman | val top-3 | val loss | epochs | "
      "seconds |\n|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> spearman;
  for (size_t rank = 0; rank < results.size(); ++rank) {
    const TrialResult& r = results[rank];
    lines += ToJson(r).dump() + "\n";
    char row[512];
    std::snprintf(row,
                  sizeof(row),
                  "| %zu | %s | %s | %d | %.4f | %.4f | %.4f | %d | %.0f |\n",
                  rank + 1,
                  TrialName(r.trial).c_str(),
                  Joined(r.assignment).c_str(),
                  r.best_epoch,
                  r.val_spearman,
                  r.val_top3,
                  r.val_loss,
                  r.epochs,
                  r.seconds);
    table += row;
    spearman.push_back(r.val_spearman);
  }
  WriteFileAtomically(out_dir + "/results.jsonl", lines);
  WriteFileAtomically(out_dir + "/results.md", table);
  fs::create_directories(out_dir + "/figures");
  viz::SaveBarChart(out_dir + "/figures/val_spearman.png",
                    spearman,
                    "validation Spearman by trial, best first (results.md)",
                    "rank",
                    0);
  return results;
}

}  // namespace nbv::vin

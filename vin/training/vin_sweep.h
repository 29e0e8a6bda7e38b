// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "store/store_reader.h"
#include "vin/training/vin_training.h"

namespace nbv::vin {

// A sweep over training parameters (`nbv_vin sweep`, docs/vin.md "Sweeps"; the role Optuna plays
// for the paper's authors): each trial is the base configuration with one value per swept key, as
// `--set key=value` would give it. A YAML file:
//
//   method: grid          # grid: every combination; random: a seeded sample of them
//   trials: 6             # random only: how many combinations (at most all of them)
//   seed: 0               # random only
//   parameters:           # training parameter keys (nbv_vin train --print-config) -> values
//     learning_rate: [0.0004, 0.0008]
//     model.head_dropout: [0.0, 0.1]
struct SweepSpace {
  enum class Method { kGrid, kRandom };
  Method method = Method::kGrid;
  int trials = 0;
  uint64_t seed = 0;
  std::vector<std::pair<std::string, std::vector<std::string>>> parameters;  // in file order
};

// Throws ConfigError naming the file, line and field for anything else.
SweepSpace ReadSweepSpace(const std::string& path);

// Each trial's assignments ("key=value", the space's key order): the grid with the last key
// varying fastest, or for kRandom the first `trials` of a seeded shuffle of it (no duplicates).
std::vector<std::vector<std::string>> SweepTrials(const SweepSpace& space);

struct TrialResult {
  int trial = 0;                        // 0-based, in SweepTrials order
  std::vector<std::string> assignment;  // key=value
  int epochs = 0;                       // epochs trained
  int best_epoch = 0;                   // of the best validation loss (the saved model)
  double val_loss = 0, val_spearman = 0, val_top3 = 0;  // at the best epoch
  double seconds = 0;
};

// Runs the trials into out_dir: `sweep.json` (the space's trials and the base configuration),
// then per trial `trial-NNN/run/` (nbv_vin train's run directory) and `trial-NNN/result.json`,
// written last, atomically. Resumable after a kill: trials with a result are kept, the first
// without one is trained again from an empty run directory; a sweep resumed with another space
// or base configuration is refused. Every trial's options are checked before the first trains.
// At the end writes results.jsonl and results.md ranked by the best epoch's validation Spearman,
// and figures/val_spearman.png; returns the results in that order.
// `on_trial` (optional) hears of each trial before it runs, or that its result was kept.
struct SweepCallbacks {
  std::function<void(
      int trial, int trials, const std::vector<std::string>& assignment, bool already_done)>
      on_trial;
  TrainCallbacks train;
};
std::vector<TrialResult> RunSweep(const store::StoreReader& reader,
                                  const TrainOptions& base,
                                  const SweepSpace& space,
                                  const std::string& out_dir,
                                  const SweepCallbacks& callbacks = {});

}  // namespace nbv::vin

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "oracle/rri_binning.h"
#include "vin/net/vin_model.h"
#include "vin/net/vin_run.h"

namespace nbv::vin {

// What a trained model predicts for a batch of candidates.
struct Prediction {
  torch::Tensor probabilities;        // [B, Nq, K] class marginals
  torch::Tensor expected_normalized;  // [B, Nq] in [0, 1], the ranking score
  torch::Tensor expected_rri;         // [B, Nq] eq. 43 with the run's monotone bin values
};

// The file that makes a directory an ensemble (WriteEnsemble).
inline constexpr char kEnsembleFile[] = "ensemble.json";
// More members than this are refused: each costs a forward pass per snippet.
inline constexpr int kMaxEnsembleMembers = 16;

// A trained model for inference: one run directory (nbv_vin train), or an ensemble directory whose
// ensemble.json lists member runs of one shape and one set of bin edges (to 1e-9, relative). The
// first member's bins label the RRIs; each member decodes its expected RRI with its own bin
// values. An ensemble predicts the mean of its members' probabilities, ranking scores and
// expected RRIs, summed in the listed order (the same bytes whatever the thread count). Why:
// draws of one configuration rank alike offline but pick differently in the closed loop, and
// their mean varies less than any one of them (docs/vin.md, "Ensembles of draws").
//
// Throws ParseError naming the file and field for a malformed ensemble.json, ConfigError naming
// both members when shapes or bin edges differ, and LoadTrainedRun's errors for a member.
class TrainedModel {
 public:
  explicit TrainedModel(const std::string& dir);

  const RunShape& shape() const { return members_.front().shape; }
  const oracle::RriBinner& bins() const { return members_.front().bins; }
  int num_members() const { return static_cast<int>(members_.size()); }
  // "<directory name>@<12 hex digits>": of model.pt's SHA-256 for a run, and for an ensemble of
  // the SHA-256 of its members' model.pt digests in order, so that any other member set or order
  // has another id.
  const std::string& id() const { return id_; }

  Prediction Predict(const VinInputs& inputs);

 private:
  std::vector<TrainedRun> members_;
  std::string id_;
};

// The member run directories an ensemble directory lists, resolved against it; {dir} for a run.
std::vector<std::string> MemberRunDirs(const std::string& dir);

// The shape of a run's or an ensemble's network (its first member's), read from config.json alone.
RunShape ModelShape(const std::string& dir);

// Writes an ensemble of `runs` (two or more run directories of nbv_vin train) to `out_dir`: each
// run's model.pt, bin_values.pt, bins.json, config.json (and metrics.jsonl when present) copied to
// out_dir/members/<index>-<run name>, and ensemble.json listing them, so that the directory is
// self-contained. Loads the result before it appears: a failure (a member that is itself an
// ensemble, shapes or bins that differ, a file that does not load) leaves nothing behind. Refuses
// an existing out_dir and a run given twice. Returns the ensemble's TrainedModel::id().
std::string WriteEnsemble(const std::vector<std::string>& runs, const std::string& out_dir);

}  // namespace nbv::vin

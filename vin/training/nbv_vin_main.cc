// SPDX-License-Identifier: Apache-2.0
// nbv_vin: train the VIN v3 candidate scorer on an offline store and evaluate it against baselines.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <deque>
#include <iostream>
#include <memory>

#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/parameter_cli.h"
#include "vin/net/trained_model.h"
#include "vin/training/vin_evaluation.h"
#include "vin/training/vin_sweep.h"
#include "vin/training/vin_training.h"

namespace {

// Progress of a training run on stderr: on a terminal the line is redrawn; in a log, one line per
// quarter epoch and one per epoch. The epoch count is the run's own, as its progress reports it.
nbv::vin::TrainCallbacks ProgressCallbacks() {
  using namespace nbv::vin;
  const bool terminal = isatty(STDERR_FILENO) != 0;
  const auto epochs = std::make_shared<int>(0);
  TrainCallbacks callbacks;
  callbacks.on_progress = [terminal, epochs](const TrainProgress& p) {
    *epochs = p.epochs;
    if (!terminal && p.snippet != p.snippets && p.snippet % std::max(1, p.snippets / 4) != 0)
      return;
    std::fprintf(stderr,
                 "%s[nbv_vin] epoch %d/%d, snippet %d/%d, loss %.4f, ETA %.0f s%s",
                 terminal ? "\r" : "",
                 p.epoch,
                 p.epochs,
                 p.snippet,
                 p.snippets,
                 p.running_loss,
                 p.eta_seconds,
                 terminal ? "   " : "\n");
  };
  callbacks.on_epoch = [terminal, epochs](const EpochMetrics& m) {
    std::fprintf(stderr,
                 "%s[nbv_vin] epoch %d/%d: lr %.2g, train loss %.4f, val loss %.4f (CORAL rel "
                 "%.3f), Spearman %.3f, "
                 "top-3 %.3f, %.0f s (%.1f s per 1000 snippets)\n",
                 terminal ? "\r" : "",
                 m.epoch,
                 *epochs,
                 m.learning_rate,
                 m.train_loss,
                 m.val_loss,
                 m.val_coral_relative,
                 m.val_spearman,
                 m.val_top3,
                 m.seconds,
                 m.seconds_per_1000_snippets);
  };
  return callbacks;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nbv::vin;
  CLI::App app{
      "VIN v3 candidate scorer: train on an offline store with the vin_features block, evaluate on "
      "a split."};
  app.require_subcommand(1);
  std::string store_dir, out;
  TrainOptions options;
  nbv::ParameterSet parameters;
  RegisterTrainOptions(&options, &parameters);
  CLI::App* train =
      app.add_subcommand("train", "Train on the train split, validate on val, write RUN/");
  train->add_option(
      "--store", store_dir, "Offline store (nbv_label --store DIR --store-blocks vin_features)");
  train->add_option(
      "--out",
      out,
      "Run directory: model.pt, bin_values.pt, bins.json, config.json, metrics.jsonl, figures/");
  std::vector<std::string> extra_train_dirs;
  train->add_option("--extra-train-store",
                    extra_train_dirs,
                    "Another store whose every sample trains too (repeatable): the states of "
                    "recorded closed-loop episodes (docs/vin.md); none of its scenes may be in "
                    "--store's val or test split");
  int epochs = 0;
  train->add_option(
      "--epochs",
      epochs,
      "Maximum epochs (same as --set epochs=N; default " + std::to_string(options.epochs) + ")");
  nbv::ParameterCli parameter_cli;
  parameter_cli.AddTo(train, "training parameters");
  std::string run, split = "test";
  CLI::App* eval = app.add_subcommand(
      "eval", "Compare the model with baselines and the oracle on a split (JSON table)");
  eval->add_option("--store", store_dir, "Offline store with the vin_features block")->required();
  eval->add_option(
      "--model", run, "Run directory written by train, or an ensemble of runs (nbv_vin ensemble)");
  eval->add_option("--split", split, "Split to evaluate")->capture_default_str();
  CLI::App* eval_entities = app.add_subcommand(
      "eval-entities",
      "The same comparison on entity labels, RRI_e (docs/entities.md; JSON table)");
  eval_entities
      ->add_option("--store", store_dir, "Offline store with the vin_features and entities blocks")
      ->required();
  std::string entity_run;
  eval_entities->add_option("--model", run, "Run directory of the scene-level model (\"vin\")");
  eval_entities->add_option("--entity-model",
                            entity_run,
                            "Run directory of an entity model (\"vin_entity\"; train --set "
                            "target=entity)");
  eval_entities->add_option("--split", split, "Split to evaluate")->capture_default_str();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Train one run per point of a parameter space (grid or seeded random), resumable; rank "
      "them by validation Spearman (results.md, figures/)");
  std::string space_path;
  sweep->add_option("--store", store_dir, "Offline store with the vin_features block")->required();
  sweep->add_option("--space", space_path, "YAML space: method, trials, seed, parameters")
      ->required();
  sweep->add_option("--out", out, "Sweep directory: trial-NNN/run, results.md, ...")->required();
  nbv::ParameterCli sweep_parameter_cli;
  sweep_parameter_cli.AddTo(sweep, "base training parameters, which every trial starts from");
  std::vector<std::string> member_runs;
  CLI::App* ensemble = app.add_subcommand(
      "ensemble",
      "Make an ensemble of trained runs of one shape and bins: a self-contained directory that "
      "every --model and model_dir takes, predicting the mean of its members");
  ensemble->add_option("runs", member_runs, "Two or more run directories of train")
      ->required()
      ->expected(2, kMaxEnsembleMembers);
  ensemble->add_option("--out", out, "Ensemble directory: ensemble.json, members/")->required();
  int threads = 2;
  app.add_option("--threads", threads, "CPU threads of LibTorch (train and eval)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    ConfigureCpuRuntime(threads);
    if (*ensemble) {
      const std::string id = WriteEnsemble(member_runs, out);
      std::cout << "{\"ensemble\": \"" << out << "\", \"id\": \"" << id
                << "\", \"members\": " << member_runs.size() << "}\n";
      return 0;
    }
    if (*eval) {
      const nbv::store::StoreReader reader(store_dir);
      std::cout << EvaluationJson(Evaluate(reader, split, run), split) << "\n";
      return 0;
    }
    if (*eval_entities) {
      const nbv::store::StoreReader reader(store_dir);
      std::cout << EvaluationJson(EvaluateEntities(reader, split, run, entity_run), split) << "\n";
      return 0;
    }
    if (*sweep) {
      sweep_parameter_cli.Apply(&parameters);
      if (sweep_parameter_cli.print_config) {
        std::cout << parameters.ToYaml();
        return 0;
      }
      const SweepSpace space = ReadSweepSpace(space_path);
      const nbv::store::StoreReader reader(store_dir);
      SweepCallbacks callbacks;
      callbacks.train = ProgressCallbacks();
      callbacks.on_trial =
          [](int trial, int trials, const std::vector<std::string>& assignment, bool done) {
            std::string text;
            for (const std::string& a : assignment) text += " " + a;
            std::fprintf(stderr,
                         "[nbv_vin sweep] trial %d/%d:%s%s\n",
                         trial + 1,
                         trials,
                         text.c_str(),
                         done ? " (done before: kept)" : "");
          };
      const std::vector<TrialResult> results = RunSweep(reader, options, space, out, callbacks);
      std::cout << nbv::ReadFile(out + "/results.md");
      return 0;
    }
    parameter_cli.Apply(&parameters);
    if (epochs > 0) parameters.Set("epochs=" + std::to_string(epochs));
    if (parameter_cli.print_config) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    if (store_dir.empty() || out.empty()) throw nbv::ConfigError("train needs --store and --out");
    std::string error;
    if (!options.Check(&error)) throw nbv::ConfigError(error);
    const nbv::store::StoreReader reader(store_dir);
    std::deque<nbv::store::StoreReader> extra_readers;  // a deque keeps their addresses
    std::vector<const nbv::store::StoreReader*> extra_train;
    for (const std::string& dir : extra_train_dirs)
      extra_train.push_back(&extra_readers.emplace_back(dir));
    std::fprintf(stderr,
                 "[nbv_vin] VIN v3 (%s target): %lld trainable parameters (+%d monotone bin "
                 "values)\n",
                 TrainTargetNames().Name(options.target).c_str(),
                 static_cast<long long>(VinModel(TrainedModelOptions(options))->NumParameters()),
                 options.num_classes);
    const std::vector<EpochMetrics> history =
        Train(reader, options, out, ProgressCallbacks(), extra_train);
    std::cout << "{\"run\": \"" << out << "\", \"epochs\": " << history.size() << "}\n";
  } catch (const std::exception& error) {
    std::cerr << "nbv_vin: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}

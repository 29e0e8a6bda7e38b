// SPDX-License-Identifier: Apache-2.0
// nbv_vin: train the VIN v3 candidate scorer on an offline store.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "vin/vin_evaluation.h"
#include "vin/vin_training.h"

int main(int argc, char** argv) {
  using namespace nbv::vin;
  CLI::App app{"VIN v3 candidate scorer: train on an offline store with the vin_features block."};
  app.require_subcommand(1);
  std::string store_dir, out;
  TrainOptions options;
  CLI::App* train = app.add_subcommand("train", "Train on the train split, validate on val, write RUN/");
  train->add_option("--store", store_dir, "Offline store (nbv_label --store DIR --store-blocks vin_features)")->required();
  train->add_option("--out", out, "Run directory: model.pt, bins.json, metrics.jsonl, config.json")->required();
  train->add_option("--epochs", options.epochs, "Epochs")->capture_default_str();
  train->add_option("--lr", options.learning_rate, "AdamW learning rate")->capture_default_str();
  train->add_option("--seed", options.seed, "Seed")->capture_default_str();
  std::string run, split = "test";
  CLI::App* eval = app.add_subcommand("eval", "Compare the model with baselines and the oracle on a split (JSON table)");
  eval->add_option("--store", store_dir, "Offline store with the vin_features block")->required();
  eval->add_option("--model", run, "Run directory written by train (model.pt, bins.json, config.json)");
  eval->add_option("--split", split, "Split to evaluate")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    torch::set_num_threads(2);
    const nbv::store::StoreReader reader(store_dir);
    if (*eval) {
      std::cout << EvaluationJson(Evaluate(reader, split, run), split) << "\n";
      return 0;
    }
    Train(reader, options, out, [&](const EpochMetrics& m) {
      std::fprintf(stderr, "[nbv_vin] epoch %d/%d: train loss %.4f, val loss %.4f (rel %.3f), Spearman %.3f, top-3 %.3f\n",
                   m.epoch, options.epochs, m.train_loss, m.val_loss, m.val_coral_relative, m.val_spearman, m.val_top3);
    });
    std::cout << "{\"run\": \"" << out << "\"}\n";
  } catch (const std::exception& error) {
    std::cerr << "nbv_vin: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}

// SPDX-License-Identifier: Apache-2.0
// nbv_store: inspect, verify, export and fit bins on an offline store of labeled snippets.
#include <CLI/CLI.hpp>
#include <iostream>

#include "dataset/export/sample_export.h"
#include "dataset/train_bins.h"
#include "store/store_info.h"
#include "store/store_verify.h"
#include "util/atomic_file.h"

int main(int argc, char** argv) {
  using namespace nbv::store;
  CLI::App app{
      "Offline store of labeled snippets: info, verify, export one sample, fit ordinal bins."};
  app.require_subcommand(1);
  std::string directory, key, out;
  int classes = 15;
  CLI::App* info = app.add_subcommand(
      "info", "JSON summary: samples and scenes per split, fields, sizes, RRI statistics");
  info->add_option("DIR", directory, "Store directory")->required();
  CLI::App* verify = app.add_subcommand(
      "verify", "Recompute every hash and check every member; non-zero exit on problems");
  verify->add_option("DIR", directory, "Store directory")->required();
  CLI::App* exporter =
      app.add_subcommand("export", "Write one sample as PLY or PCD point clouds and JSON");
  exporter->add_option("DIR", directory, "Store directory")->required();
  exporter->add_option("--key", key, "Sample key (see index.jsonl)")->required();
  exporter->add_option("--out", out, "Output directory")->required();
  std::string cloud_format = "ply";
  exporter->add_option("--cloud-format", cloud_format, "ply or pcd (binary PCD for PCL tools)")
      ->check(CLI::IsMember(nbv::geometry::PointCloudFormatNames().Names()))
      ->capture_default_str();
  nbv::dataset::ExportOptions export_options;
  exporter->add_flag("--candidate-clouds",
                     export_options.candidate_clouds,
                     "Also each candidate's points, from the depths block (--store-blocks depths)");
  CLI::App* fit = app.add_subcommand("fit-bins", "Fit K quantile bins on the train split's RRIs");
  fit->add_option("DIR", directory, "Store directory")->required();
  fit->add_option("--k", classes, "Number of ordinal classes")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  fit->add_option("--out", out, "Output bins.json")->required();
  CLI11_PARSE(app, argc, argv);

  try {
    if (*verify) {
      const std::vector<StoreProblem> problems = VerifyStore(directory);
      for (const StoreProblem& problem : problems) {
        std::cerr << "nbv_store verify: " << (problem.shard.empty() ? "" : problem.shard + ": ")
                  << (problem.key.empty() ? "" : problem.key + ": ") << problem.message << "\n";
      }
      std::cout << "{\"store\": \"" << directory << "\", \"problems\": " << problems.size()
                << "}\n";
      return problems.empty() ? 0 : 1;
    }
    const StoreReader reader(directory);
    if (*info) {
      std::cout << StoreInfoJson(reader) << "\n";
    } else if (*exporter) {
      export_options.cloud_format = nbv::geometry::PointCloudFormatNames().Parse(cloud_format);
      nbv::dataset::ExportSample(reader, key, out, export_options);
      std::cout << "{\"key\": \"" << key << "\", \"out\": \"" << out << "\"}\n";
    } else {
      const nbv::oracle::RriBinner binner = nbv::dataset::FitBinsOnTrain(reader, classes);
      nbv::WriteFileAtomically(
          out, nbv::dataset::BinsJsonWithProvenance(binner, reader, reader.Split("train").size()));
      std::cout << "{\"bins\": \"" << out << "\", \"classes\": " << classes << "}\n";
    }
  } catch (const std::exception& error) {
    std::cerr << "nbv_store: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}

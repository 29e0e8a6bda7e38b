// SPDX-License-Identifier: Apache-2.0
#include "vin/net/vin_run.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::vin {

RunShape RunShape::Of(const FeatureOptions& features, const VinModelOptions& model) {
  if (features.pool_grid != model.pool_grid || features.semidense_grid != model.semidense_grid) {
    throw ConfigError("feature pool_grid/semidense_grid (" + std::to_string(features.pool_grid) +
                      "/" + std::to_string(features.semidense_grid) +
                      ") differ from the model's (" + std::to_string(model.pool_grid) + "/" +
                      std::to_string(model.semidense_grid) + ")");
  }
  RunShape shape;
  shape.grid_size = features.grid_size;
  shape.half_extent_m = features.half_extent_m;
  shape.pool_grid = model.pool_grid;
  shape.semidense_grid = model.semidense_grid;
  shape.num_classes = model.num_classes;
  shape.trajectory_encoder = model.trajectory_encoder;
  shape.entity_features = model.entity_features;
  shape.view_ray_features = model.view_ray_features;
  shape.view_ray_grid = model.view_ray_grid;
  shape.view_ray_map_channels = model.view_ray_map_channels;
  shape.field_dim = model.field_dim;
  shape.pose_hidden = model.pose_hidden;
  shape.pose_dim = model.pose_dim;
  shape.grid_channels = model.grid_channels;
  shape.grid_dim = model.grid_dim;
  shape.head_hidden = model.head_hidden;
  return shape;
}

RunShape RunShape::FromConfig(const std::string& config_text, const std::string& config_path) {
  nlohmann::json config;
  try {
    config = nlohmann::json::parse(config_text);
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(config_path, error.what());
  }
  if (!config.contains("shape") || !config["shape"].is_object()) {
    throw ParseError(config_path, 0, "shape", "missing (a run written by nbv_vin train has it)");
  }
  const nlohmann::json& json = config["shape"];
  auto integer = [&](const char* field, int low) {
    if (!json.contains(field) || !json[field].is_number_integer() || json[field].get<int>() < low) {
      throw ParseError(config_path,
                       0,
                       std::string("shape.") + field,
                       "expected an integer >= " + std::to_string(low));
    }
    return json[field].get<int>();
  };
  RunShape shape;
  shape.grid_size = integer("grid_size", 2);
  shape.pool_grid = integer("pool_grid", 1);
  shape.semidense_grid = integer("semidense_grid", 1);
  shape.num_classes = integer("num_classes", 2);
  if (!json.contains("half_extent_m") || !json["half_extent_m"].is_number() ||
      !(json["half_extent_m"].get<double>() > 0) ||
      !std::isfinite(json["half_extent_m"].get<double>())) {
    throw ParseError(config_path, 0, "shape.half_extent_m", "expected a finite number > 0");
  }
  shape.half_extent_m = json["half_extent_m"].get<double>();
  if (json.contains("trajectory_encoder")) {
    if (!json["trajectory_encoder"].is_boolean())
      throw ParseError(config_path, 0, "shape.trajectory_encoder", "expected true or false");
    shape.trajectory_encoder = json["trajectory_encoder"].get<bool>();
  }
  if (json.contains("entity_features")) shape.entity_features = integer("entity_features", 0);
  if (json.contains("view_ray_features")) {
    shape.view_ray_features = integer("view_ray_features", 0);
    shape.view_ray_grid = integer("view_ray_grid", 1);
  }
  if (json.contains("view_ray_map_channels"))
    shape.view_ray_map_channels = integer("view_ray_map_channels", 0);
  if (json.contains("field_dim")) {
    shape.field_dim = integer("field_dim", 1);
    shape.pose_hidden = integer("pose_hidden", 1);
    shape.pose_dim = integer("pose_dim", 1);
    shape.grid_channels = integer("grid_channels", 1);
    shape.grid_dim = integer("grid_dim", 1);
    shape.head_hidden = integer("head_hidden", 1);
  }
  std::string error;
  if (!shape.Model().Check(&error)) throw ParseError(config_path, 0, "shape", error);
  return shape;
}

std::string RunShape::ToJson() const {
  return nlohmann::json{{"grid_size", grid_size},
                        {"half_extent_m", half_extent_m},
                        {"pool_grid", pool_grid},
                        {"semidense_grid", semidense_grid},
                        {"num_classes", num_classes},
                        {"trajectory_encoder", trajectory_encoder},
                        {"entity_features", entity_features},
                        {"view_ray_features", view_ray_features},
                        {"view_ray_grid", view_ray_grid},
                        {"view_ray_map_channels", view_ray_map_channels},
                        {"field_dim", field_dim},
                        {"pose_hidden", pose_hidden},
                        {"pose_dim", pose_dim},
                        {"grid_channels", grid_channels},
                        {"grid_dim", grid_dim},
                        {"head_hidden", head_hidden}}
      .dump();
}

FeatureOptions RunShape::Features() const {
  FeatureOptions features;
  features.grid_size = grid_size;
  features.half_extent_m = half_extent_m;
  features.pool_grid = pool_grid;
  features.semidense_grid = semidense_grid;
  return features;
}

VinModelOptions RunShape::Model() const {
  VinModelOptions options;
  options.num_classes = num_classes;
  options.pool_grid = pool_grid;
  options.semidense_grid = semidense_grid;
  options.trajectory_encoder = trajectory_encoder;
  options.entity_features = entity_features;
  options.view_ray_features = view_ray_features;
  options.view_ray_grid = view_ray_grid;
  options.view_ray_map_channels = view_ray_map_channels;
  options.scene_channels = scene_channels();
  options.field_dim = field_dim;
  options.pose_hidden = pose_hidden;
  options.pose_dim = pose_dim;
  options.grid_channels = grid_channels;
  options.grid_dim = grid_dim;
  options.head_hidden = head_hidden;
  return options;
}

void RunShape::CheckFeatures(const FeatureOptions& features, const std::string& run_dir) const {
  auto check = [&](const char* field, double run_value, double feature_value) {
    if (run_value != feature_value) {
      throw ConfigError("vin." + std::string(field) + " = " + std::to_string(feature_value) +
                        ", but the run " + run_dir + " was trained with " +
                        std::to_string(run_value) + " (its config.json shape)");
    }
  };
  check("grid_size", grid_size, features.grid_size);
  check("half_extent_m", half_extent_m, features.half_extent_m);
  check("pool_grid", pool_grid, features.pool_grid);
  check("semidense_grid", semidense_grid, features.semidense_grid);
}

TrainedRun LoadTrainedRun(const std::string& run_dir) {
  TrainedRun run;
  const std::string bins_path = run_dir + "/bins.json", config_path = run_dir + "/config.json";
  run.bins = oracle::RriBinner::FromJson(ReadFile(bins_path), bins_path);
  run.shape = RunShape::FromConfig(ReadFile(config_path), config_path);
  if (run.shape.num_classes != run.bins.num_classes) {
    throw ParseError(config_path,
                     0,
                     "shape.num_classes",
                     std::to_string(run.shape.num_classes) + " does not match the " +
                         std::to_string(run.bins.num_classes) + " classes of " + bins_path);
  }
  run.model = VinModel(run.shape.Model());
  run.bin_values =
      MonotoneBinValues(std::vector<double>(run.bins.bin_means.begin(), run.bins.bin_means.end()));
  try {
    torch::load(run.model, run_dir + "/model.pt");
  } catch (const std::exception& error) {
    throw ParseError(run_dir + "/model.pt",
                     "cannot load a VIN v3 model with " + std::to_string(run.bins.num_classes) +
                         " classes: " + error.what());
  }
  try {
    torch::load(run.bin_values, run_dir + "/bin_values.pt");
  } catch (const std::exception& error) {
    throw ParseError(run_dir + "/bin_values.pt",
                     "cannot load " + std::to_string(run.bins.num_classes) +
                         " monotone bin values: " + error.what());
  }
  run.model->eval();
  return run;
}

}  // namespace nbv::vin

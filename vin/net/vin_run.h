// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "oracle/rri_binning.h"
#include "vin/features/vin_features.h"
#include "vin/net/vin_model.h"

namespace nbv::vin {

// The shapes a run's network was trained on. Train records them in config.json ("shape") and
// LoadTrainedRun reads them back, so that the scorer and evaluation take them from the run instead
// of repeating constants; feature options that would feed other shapes are refused.
struct RunShape {
  int grid_size = 48;               // V of the scene field
  double half_extent_m = 2.0;       // of the voxel cube
  int pool_grid = 5;                // G_pool: voxel tokens and voxel-projection statistics
  int semidense_grid = 12;          // G_sem
  int num_classes = 15;             // K
  bool trajectory_encoder = false;  // the model's (runs written before it have none: false)
  // An entity model's per-candidate entity features (EntityFeatures::kCount), its field then
  // carrying the box channel; 0: a scene model (runs written before entity models: 0).
  int entity_features = 0;
  // The view-ray branch's per-candidate features and rays per side (runs before it: 0 and 16).
  int view_ray_features = 0;
  int view_ray_grid = 16;
  // The view-ray map's channels (runs before it: 0).
  int view_ray_map_channels = 0;
  // The network's widths (VinModelOptions; runs before they were recorded: the defaults).
  int field_dim = 24, pose_hidden = 128, pose_dim = 32, grid_channels = 8, grid_dim = 16,
      head_hidden = 192;

  bool entity_model() const { return entity_features > 0; }
  int scene_channels() const { return kNumSceneChannels + (entity_model() ? 1 : 0); }

  // The shape that `features` and `model` produce and expect.
  static RunShape Of(const FeatureOptions& features, const VinModelOptions& model);
  // The "shape" object of `config_path` (a run's config.json); ParseError naming the path and
  // field when it is absent or malformed.
  static RunShape FromConfig(const std::string& config_text, const std::string& config_path);
  std::string ToJson() const;
  // Throws ConfigError naming `run_dir`, the field and both values when `features` differ.
  void CheckFeatures(const FeatureOptions& features, const std::string& run_dir) const;
  // The default feature options with this shape's grid, extent, pool grid and image grid: what
  // nbv_label computes the stored vin_features block with for a run of this shape.
  FeatureOptions Features() const;
  // The model options of this shape (the defaults for everything a shape does not record).
  VinModelOptions Model() const;
};

// A run directory written by Train (model.pt, bin_values.pt, bins.json, config.json), loaded for
// inference (model in eval mode). Throws ParseError naming the file when config.json and bins.json
// disagree or model.pt does not load.
struct TrainedRun {
  RunShape shape;
  VinModel model{nullptr};
  MonotoneBinValues bin_values{nullptr};
  oracle::RriBinner bins;
};
TrainedRun LoadTrainedRun(const std::string& run_dir);

}  // namespace nbv::vin

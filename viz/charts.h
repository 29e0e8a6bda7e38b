// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "viz/top_view.h"

namespace nbv::viz {

// Small PNG charts for diagnostics (OpenCV inside charts.cc). Each writes its file atomically.

// Bars of `values` in order; the bar at `highlight` (if >= 0) is drawn in a second colour.
void SaveBarChart(const std::string& path,
                  const std::vector<double>& values,
                  const std::string& title,
                  const std::string& x_label,
                  int highlight = -1);

// A grid of histograms, one per series, over a common [min, max] range with `bins` bins.
void SaveHistogramGrid(const std::string& path,
                       const std::vector<std::vector<float>>& series,
                       const std::vector<std::string>& titles,
                       int columns,
                       int bins,
                       const std::string& title);

// A grid of single-channel float images (width x height, row-major) in a colour map over
// [value_min, value_max]; exact zeros (invalid pixels) are drawn black.
void SaveImageGrid(const std::string& path,
                   const std::vector<std::vector<float>>& images,
                   int width,
                   int height,
                   int columns,
                   double value_min,
                   double value_max,
                   const std::vector<std::string>& titles);

// Named y values over common x values, optionally with a band (e.g. +- one standard deviation)
// drawn shaded behind the line: band_low and band_high empty or as long as values.
struct Series {
  std::string name;
  std::vector<double> values;
  std::vector<double> band_low = {}, band_high = {};
};

// Two line-chart panels side by side over the same x (e.g. losses left, metrics right), each with
// its own y range and a legend.
void SaveLineChart(const std::string& path,
                   const std::vector<double>& x,
                   const std::vector<Series>& left,
                   const std::vector<Series>& right,
                   const std::string& title,
                   const std::string& x_label);

// A matrix (rows x columns, e.g. a confusion matrix) as a heat map with its counts written in.
void SaveMatrix(const std::string& path,
                const std::vector<std::vector<double>>& matrix,
                const std::string& title,
                const std::string& x_label,
                const std::string& y_label);

// One histogram of `values` with vertical lines at `markers` (e.g. bin edges).
void SaveHistogramWithMarkers(const std::string& path,
                              const std::vector<float>& values,
                              int bins,
                              const std::vector<double>& markers,
                              const std::string& title,
                              const std::string& x_label);

}  // namespace nbv::viz

// SPDX-License-Identifier: Apache-2.0
#include "viz/charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "util/atomic_file.h"

namespace nbv::viz {
namespace {

void Save(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw std::runtime_error("cannot encode PNG for " + path);
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

void Text(cv::Mat* image, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

std::string Format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  return buffer;
}

}  // namespace

void SaveBarChart(const std::string& path, const std::vector<double>& values, const std::string& title,
                  const std::string& x_label, int highlight) {
  const int width = 900, height = 420, left = 70, right = 20, top = 40, bottom = 50;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(&image, title, cv::Point(left, 25), 0.55);
  if (!values.empty()) {
    double low = std::min(0.0, *std::min_element(values.begin(), values.end()));
    double high = std::max(0.0, *std::max_element(values.begin(), values.end()));
    if (high == low) high = low + 1;
    auto y_of = [&](double v) { return top + static_cast<int>((high - v) / (high - low) * (height - top - bottom)); };
    const double bar = static_cast<double>(width - left - right) / values.size();
    for (size_t i = 0; i < values.size(); ++i) {
      const int x0 = left + static_cast<int>(i * bar), x1 = left + static_cast<int>((i + 1) * bar) - 1;
      const cv::Scalar colour = static_cast<int>(i) == highlight ? cv::Scalar(40, 40, 220) : cv::Scalar(200, 120, 40);
      cv::rectangle(image, cv::Point(x0, y_of(std::max(values[i], 0.0))), cv::Point(std::max(x0, x1), y_of(std::min(values[i], 0.0))),
                    colour, cv::FILLED);
    }
    cv::line(image, cv::Point(left, y_of(0)), cv::Point(width - right, y_of(0)), cv::Scalar(0, 0, 0));
    for (const double tick : {low, 0.5 * (low + high), high}) {
      Text(&image, Format(tick), cv::Point(5, y_of(tick) + 4));
      cv::line(image, cv::Point(left - 4, y_of(tick)), cv::Point(left, y_of(tick)), cv::Scalar(0, 0, 0));
    }
  }
  Text(&image, x_label, cv::Point(left, height - 15));
  Save(path, image);
}

void SaveHistogramGrid(const std::string& path, const std::vector<std::vector<float>>& series,
                       const std::vector<std::string>& titles, int columns, int bins, const std::string& title) {
  const int cell_w = 300, cell_h = 200, header = 30;
  const int count = static_cast<int>(series.size());
  const int rows = std::max(1, (count + columns - 1) / columns);
  cv::Mat image(header + rows * cell_h, columns * cell_w, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(&image, title, cv::Point(10, 20), 0.55);
  float low = INFINITY, high = -INFINITY;
  for (const auto& values : series) {
    for (const float v : values) {
      low = std::min(low, v);
      high = std::max(high, v);
    }
  }
  if (!(high > low)) high = low + 1;
  for (int s = 0; s < count; ++s) {
    std::vector<int> counts(bins, 0);
    for (const float v : series[s]) counts[std::min(bins - 1, static_cast<int>((v - low) / (high - low) * bins))]++;
    const int peak = std::max(1, *std::max_element(counts.begin(), counts.end()));
    const int x0 = (s % columns) * cell_w + 10, y0 = header + (s / columns) * cell_h;
    const int plot_w = cell_w - 20, plot_h = cell_h - 45;
    for (int b = 0; b < bins; ++b) {
      const int h = counts[b] * plot_h / peak;
      cv::rectangle(image, cv::Point(x0 + b * plot_w / bins, y0 + 20 + plot_h - h),
                    cv::Point(x0 + (b + 1) * plot_w / bins - 1, y0 + 20 + plot_h), cv::Scalar(200, 120, 40), cv::FILLED);
    }
    Text(&image, s < static_cast<int>(titles.size()) ? titles[s] : "", cv::Point(x0, y0 + 14));
    Text(&image, Format(low), cv::Point(x0, y0 + cell_h - 8), 0.4);
    Text(&image, Format(high), cv::Point(x0 + plot_w - 40, y0 + cell_h - 8), 0.4);
  }
  Save(path, image);
}

void SaveImageGrid(const std::string& path, const std::vector<std::vector<float>>& images, int width, int height,
                   int columns, double value_min, double value_max, const std::vector<std::string>& titles) {
  const int scale = std::max(1, 240 / std::max(width, height));
  const int cell_w = width * scale + 10, cell_h = height * scale + 24;
  const int count = static_cast<int>(images.size());
  const int rows = std::max(1, (count + columns - 1) / columns);
  cv::Mat canvas(rows * cell_h, columns * cell_w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < count; ++i) {
    cv::Mat gray(height, width, CV_8UC1);
    cv::Mat invalid(height, width, CV_8UC1);
    for (int p = 0; p < width * height; ++p) {
      const float v = images[i][p];
      gray.data[p] = static_cast<unsigned char>(std::clamp((v - value_min) / (value_max - value_min), 0.0, 1.0) * 255);
      invalid.data[p] = v == 0.0f ? 255 : 0;
    }
    cv::Mat colour;
    cv::applyColorMap(gray, colour, cv::COLORMAP_TURBO);
    colour.setTo(cv::Scalar(0, 0, 0), invalid);
    cv::resize(colour, colour, cv::Size(width * scale, height * scale), 0, 0, cv::INTER_NEAREST);
    const int x0 = (i % columns) * cell_w + 5, y0 = (i / columns) * cell_h + 20;
    colour.copyTo(canvas(cv::Rect(x0, y0, colour.cols, colour.rows)));
    Text(&canvas, i < static_cast<int>(titles.size()) ? titles[i] : "", cv::Point(x0, y0 - 5), 0.4);
  }
  Save(path, canvas);
}

}  // namespace nbv::viz

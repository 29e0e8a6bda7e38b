// SPDX-License-Identifier: Apache-2.0
#include "viz/charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "util/atomic_file.h"
#include "util/errors.h"
#include "viz/png.h"

namespace nbv::viz {
namespace {

void Save(const std::string& path, const cv::Mat& image) { WritePng(path, image); }

void Text(cv::Mat* image, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(
      *image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

std::string Format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  return buffer;
}

}  // namespace

void SaveBarChart(const std::string& path,
                  const std::vector<double>& values,
                  const std::string& title,
                  const std::string& x_label,
                  int highlight) {
  const int width = 900, height = 420, left = 70, right = 20, top = 40, bottom = 50;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(&image, title, cv::Point(left, 25), 0.55);
  if (!values.empty()) {
    double low = std::min(0.0, *std::min_element(values.begin(), values.end()));
    double high = std::max(0.0, *std::max_element(values.begin(), values.end()));
    if (high == low) high = low + 1;
    auto y_of = [&](double v) {
      return top + static_cast<int>((high - v) / (high - low) * (height - top - bottom));
    };
    const double bar = static_cast<double>(width - left - right) / values.size();
    for (size_t i = 0; i < values.size(); ++i) {
      const int x0 = left + static_cast<int>(i * bar),
                x1 = left + static_cast<int>((i + 1) * bar) - 1;
      const cv::Scalar colour =
          static_cast<int>(i) == highlight ? cv::Scalar(40, 40, 220) : cv::Scalar(200, 120, 40);
      cv::rectangle(image,
                    cv::Point(x0, y_of(std::max(values[i], 0.0))),
                    cv::Point(std::max(x0, x1), y_of(std::min(values[i], 0.0))),
                    colour,
                    cv::FILLED);
    }
    cv::line(
        image, cv::Point(left, y_of(0)), cv::Point(width - right, y_of(0)), cv::Scalar(0, 0, 0));
    for (const double tick : {low, 0.5 * (low + high), high}) {
      Text(&image, Format(tick), cv::Point(5, y_of(tick) + 4));
      cv::line(
          image, cv::Point(left - 4, y_of(tick)), cv::Point(left, y_of(tick)), cv::Scalar(0, 0, 0));
    }
  }
  Text(&image, x_label, cv::Point(left, height - 15));
  Save(path, image);
}

void SaveHistogramGrid(const std::string& path,
                       const std::vector<std::vector<float>>& series,
                       const std::vector<std::string>& titles,
                       int columns,
                       int bins,
                       const std::string& title) {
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
    for (const float v : series[s])
      counts[std::min(bins - 1, static_cast<int>((v - low) / (high - low) * bins))]++;
    const int peak = std::max(1, *std::max_element(counts.begin(), counts.end()));
    const int x0 = (s % columns) * cell_w + 10, y0 = header + (s / columns) * cell_h;
    const int plot_w = cell_w - 20, plot_h = cell_h - 45;
    for (int b = 0; b < bins; ++b) {
      const int h = counts[b] * plot_h / peak;
      cv::rectangle(image,
                    cv::Point(x0 + b * plot_w / bins, y0 + 20 + plot_h - h),
                    cv::Point(x0 + (b + 1) * plot_w / bins - 1, y0 + 20 + plot_h),
                    cv::Scalar(200, 120, 40),
                    cv::FILLED);
    }
    Text(&image, s < static_cast<int>(titles.size()) ? titles[s] : "", cv::Point(x0, y0 + 14));
    Text(&image, Format(low), cv::Point(x0, y0 + cell_h - 8), 0.4);
    Text(&image, Format(high), cv::Point(x0 + plot_w - 40, y0 + cell_h - 8), 0.4);
  }
  Save(path, image);
}

void SaveImageGrid(const std::string& path,
                   const std::vector<std::vector<float>>& images,
                   int width,
                   int height,
                   int columns,
                   double value_min,
                   double value_max,
                   const std::vector<std::string>& titles) {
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
      gray.data[p] = static_cast<unsigned char>(
          std::clamp((v - value_min) / (value_max - value_min), 0.0, 1.0) * 255);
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

namespace {

const cv::Scalar kPalette[] = {
    {200, 120, 40}, {40, 40, 220}, {60, 160, 60}, {160, 60, 160}, {0, 150, 220}, {90, 90, 90}};

// One line panel in `area` of `image`.
void DrawLines(cv::Mat* image,
               const cv::Rect& area,
               const std::vector<double>& x,
               const std::vector<Series>& series,
               const std::string& x_label) {
  double x_low = INFINITY, x_high = -INFINITY, y_low = INFINITY, y_high = -INFINITY;
  for (const double v : x) {
    x_low = std::min(x_low, v);
    x_high = std::max(x_high, v);
  }
  for (const Series& s : series) {
    for (const std::vector<double>* values : {&s.values, &s.band_low, &s.band_high}) {
      for (const double v : *values) {
        if (!std::isfinite(v)) continue;
        y_low = std::min(y_low, v);
        y_high = std::max(y_high, v);
      }
    }
  }
  if (!(x_high > x_low)) x_high = x_low + 1;
  if (!(y_high > y_low)) y_high = y_low + 1;
  const int left = area.x + 55, right = area.x + area.width - 10, top = area.y + 10,
            bottom = area.y + area.height - 40;
  auto point = [&](double px, double py) {
    return cv::Point(left + static_cast<int>((px - x_low) / (x_high - x_low) * (right - left)),
                     bottom - static_cast<int>((py - y_low) / (y_high - y_low) * (bottom - top)));
  };
  cv::rectangle(*image, cv::Point(left, top), cv::Point(right, bottom), cv::Scalar(0, 0, 0));
  for (const double tick : {y_low, 0.5 * (y_low + y_high), y_high})
    Text(image, Format(tick), cv::Point(area.x + 2, point(x_low, tick).y + 4), 0.4);
  Text(image, Format(x_low), cv::Point(left, bottom + 15), 0.4);
  Text(image, Format(x_high), cv::Point(right - 25, bottom + 15), 0.4);
  Text(image, x_label, cv::Point((left + right) / 2 - 20, bottom + 32), 0.45);
  for (size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar colour = kPalette[s % (sizeof(kPalette) / sizeof(kPalette[0]))];
    const Series& band = series[s];
    const size_t band_size = std::min({x.size(), band.band_low.size(), band.band_high.size()});
    if (band_size >= 2) {
      std::vector<cv::Point> polygon;
      for (size_t i = 0; i < band_size; ++i) polygon.push_back(point(x[i], band.band_high[i]));
      for (size_t i = band_size; i-- > 0;) polygon.push_back(point(x[i], band.band_low[i]));
      cv::Mat overlay = image->clone();
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{polygon}, colour, cv::LINE_AA);
      cv::addWeighted(overlay, 0.18, *image, 0.82, 0.0, *image);
    }
    for (size_t i = 0; i + 1 < std::min(x.size(), series[s].values.size()); ++i) {
      if (std::isfinite(series[s].values[i]) && std::isfinite(series[s].values[i + 1])) {
        cv::line(*image,
                 point(x[i], series[s].values[i]),
                 point(x[i + 1], series[s].values[i + 1]),
                 colour,
                 2,
                 cv::LINE_AA);
      }
    }
    if (series[s].values.size() == 1)
      cv::circle(*image, point(x[0], series[s].values[0]), 3, colour, cv::FILLED);
    cv::line(*image,
             cv::Point(left + 10, top + 15 + 18 * static_cast<int>(s)),
             cv::Point(left + 30, top + 15 + 18 * static_cast<int>(s)),
             colour,
             2);
    Text(image, series[s].name, cv::Point(left + 35, top + 19 + 18 * static_cast<int>(s)), 0.4);
  }
}

}  // namespace

void SaveLineChart(const std::string& path,
                   const std::vector<double>& x,
                   const std::vector<Series>& left,
                   const std::vector<Series>& right,
                   const std::string& title,
                   const std::string& x_label) {
  const int panel_w = 520, height = 380, header = 30;
  cv::Mat image(height + header, 2 * panel_w, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(&image, title, cv::Point(10, 20), 0.55);
  DrawLines(&image, cv::Rect(0, header, panel_w, height), x, left, x_label);
  DrawLines(&image, cv::Rect(panel_w, header, panel_w, height), x, right, x_label);
  Save(path, image);
}

void SaveMatrix(const std::string& path,
                const std::vector<std::vector<double>>& matrix,
                const std::string& title,
                const std::string& x_label,
                const std::string& y_label) {
  const int rows = static_cast<int>(matrix.size()),
            columns = rows > 0 ? static_cast<int>(matrix[0].size()) : 0;
  const int cell = 40, left = 60, top = 50;
  cv::Mat image(top + rows * cell + 40,
                std::max(left + columns * cell + 20, 560),
                CV_8UC3,
                cv::Scalar(255, 255, 255));
  Text(&image, title, cv::Point(10, 20), 0.5);
  double peak = 0;
  for (const auto& row : matrix) {
    for (const double v : row) peak = std::max(peak, v);
  }
  for (int r = 0; r < rows; ++r) {
    // Rows are normalised for colour so that rare true bins stay readable.
    double row_sum = 0;
    for (const double v : matrix[r]) row_sum += v;
    for (int c = 0; c < columns; ++c) {
      const double share = row_sum > 0 ? matrix[r][c] / row_sum : 0;
      cv::Mat pixel(1, 1, CV_8UC1, cv::Scalar(static_cast<int>(std::clamp(share, 0.0, 1.0) * 255)));
      cv::Mat colour;
      cv::applyColorMap(pixel, colour, cv::COLORMAP_VIRIDIS);
      const cv::Vec3b bgr = colour.at<cv::Vec3b>(0, 0);
      const cv::Rect box(left + c * cell, top + r * cell, cell - 1, cell - 1);
      cv::rectangle(image, box, cv::Scalar(bgr[0], bgr[1], bgr[2]), cv::FILLED);
      if (matrix[r][c] > 0) {
        cv::putText(image,
                    Format(matrix[r][c]),
                    cv::Point(box.x + 3, box.y + 24),
                    cv::FONT_HERSHEY_SIMPLEX,
                    0.35,
                    share > 0.5 ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255),
                    1,
                    cv::LINE_AA);
      }
    }
    Text(&image, std::to_string(r), cv::Point(left - 25, top + r * cell + 25), 0.4);
  }
  for (int c = 0; c < columns; ++c)
    Text(&image, std::to_string(c), cv::Point(left + c * cell + 12, top - 5), 0.4);
  Text(&image,
       x_label + " (columns), " + y_label + " (rows)",
       cv::Point(left, top + rows * cell + 25),
       0.45);
  Save(path, image);
}

void SaveHistogramWithMarkers(const std::string& path,
                              const std::vector<float>& values,
                              int bins,
                              const std::vector<double>& markers,
                              const std::string& title,
                              const std::string& x_label) {
  const int width = 900, height = 420, left = 60, right = 20, top = 40, bottom = 50;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(&image, title, cv::Point(left, 25), 0.55);
  double low = INFINITY, high = -INFINITY;
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    low = std::min<double>(low, v);
    high = std::max<double>(high, v);
  }
  if (!(high > low)) high = low + 1;
  std::vector<int> counts(std::max(bins, 1), 0);
  for (const float v : values) {
    if (std::isfinite(v))
      counts[std::min(bins - 1, static_cast<int>((v - low) / (high - low) * bins))]++;
  }
  const int peak = std::max(1, *std::max_element(counts.begin(), counts.end()));
  auto x_of = [&](double v) {
    return left + static_cast<int>((v - low) / (high - low) * (width - left - right));
  };
  for (int b = 0; b < bins; ++b) {
    const int h = counts[b] * (height - top - bottom) / peak;
    cv::rectangle(image,
                  cv::Point(x_of(low + b * (high - low) / bins), height - bottom - h),
                  cv::Point(x_of(low + (b + 1) * (high - low) / bins) - 1, height - bottom),
                  cv::Scalar(200, 120, 40),
                  cv::FILLED);
  }
  for (const double m : markers) {
    if (m >= low && m <= high)
      cv::line(image,
               cv::Point(x_of(m), top),
               cv::Point(x_of(m), height - bottom),
               cv::Scalar(40, 40, 220),
               1);
  }
  Text(&image, Format(low), cv::Point(left, height - bottom + 15), 0.4);
  Text(&image, Format(high), cv::Point(width - right - 40, height - bottom + 15), 0.4);
  Text(&image, std::to_string(peak), cv::Point(5, top + 5), 0.4);
  Text(&image, x_label, cv::Point(width / 2, height - 15));
  Save(path, image);
}

}  // namespace nbv::viz

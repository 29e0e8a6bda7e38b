// SPDX-License-Identifier: Apache-2.0
#include "tests/support/figure_check.h"

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace nbv::testing {

void CheckFigure(const std::string& path, int min_width, int min_height) {
  INFO(path);
  const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(image.empty());
  CHECK(image.cols >= min_width);
  CHECK(image.rows >= min_height);
  double low = 0, high = 0;
  cv::minMaxLoc(image, &low, &high);
  CHECK(high > low);
}

}  // namespace nbv::testing

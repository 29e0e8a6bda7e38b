// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace nbv::viz {

// The PNG bytes of `image` (8-bit gray, BGR or BGRA, or 16-bit gray). Throws SystemError naming
// `what` when OpenCV cannot encode it. Only viz/ sources include this header (it brings OpenCV).
std::string EncodePng(const cv::Mat& image, const std::string& what);

// EncodePng, written atomically to `path` (complete or not at all).
void WritePng(const std::string& path, const cv::Mat& image);

}  // namespace nbv::viz

// SPDX-License-Identifier: Apache-2.0
#include "viz/png.h"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::viz {

std::string EncodePng(const cv::Mat& image, const std::string& what) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw SystemError("cannot encode PNG for " + what);
  return std::string(png.begin(), png.end());
}

void WritePng(const std::string& path, const cv::Mat& image) {
  WriteFileAtomically(path, EncodePng(image, path));
}

}  // namespace nbv::viz

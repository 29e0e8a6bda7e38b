// SPDX-License-Identifier: Apache-2.0
#include "util/zstd_codec.h"

#include <zstd.h>

#include "util/check.h"
#include "util/errors.h"

namespace nbv {

std::string ZstdCompress(const std::string& bytes, int level) {
  std::string frame(ZSTD_compressBound(bytes.size()), '\0');
  const size_t size = ZSTD_compress(frame.data(), frame.size(), bytes.data(), bytes.size(), level);
  NBV_CHECK(!ZSTD_isError(size)) << "zstd: " << ZSTD_getErrorName(size);
  frame.resize(size);
  return frame;
}

std::string ZstdDecompress(const std::string& frame, const std::string& what, size_t max_bytes) {
  const unsigned long long declared = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR)
    throw ParseError(what, "not a zstd frame (" + std::to_string(frame.size()) + " bytes)");
  if (declared == ZSTD_CONTENTSIZE_UNKNOWN)
    throw ParseError(what, "the zstd frame does not declare its decompressed size");
  if (declared > max_bytes) {
    throw ParseError(what,
                     "the zstd frame declares " + std::to_string(declared) +
                         " bytes, more than the " + std::to_string(max_bytes) + " allowed");
  }
  std::string bytes(static_cast<size_t>(declared), '\0');
  const size_t size = ZSTD_decompress(bytes.data(), bytes.size(), frame.data(), frame.size());
  if (ZSTD_isError(size))
    throw ParseError(what, std::string("corrupt zstd frame: ") + ZSTD_getErrorName(size));
  if (size != bytes.size()) {
    throw ParseError(what,
                     "the zstd frame holds " + std::to_string(size) + " bytes, its header says " +
                         std::to_string(declared));
  }
  return bytes;
}

}  // namespace nbv

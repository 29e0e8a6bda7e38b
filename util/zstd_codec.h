// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>

namespace nbv {

// One zstd frame (libzstd), with the decompressed size in its header so that a reader can bound
// what it allocates before it decompresses. Single-threaded at a fixed level: the same bytes and
// level give the same frame, whatever the caller's thread count.
std::string ZstdCompress(const std::string& bytes, int level);

// The bytes of one zstd frame. Throws ParseError naming `what` when the data is no zstd frame,
// does not declare its size, declares more than max_bytes, or does not decompress to exactly
// what it declares.
std::string ZstdDecompress(const std::string& frame, const std::string& what, size_t max_bytes);

}  // namespace nbv

// SPDX-License-Identifier: Apache-2.0
#include "util/zstd_codec.h"

#include <catch2/catch.hpp>
#include <random>

#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv {
namespace {

// Bytes like a store's scene field: long runs of a few repeated float vectors, and some noise.
std::string FieldLikeBytes() {
  std::mt19937 random(7);
  std::string bytes;
  for (int run = 0; run < 400; ++run) {
    const float value = static_cast<float>(random() % 5) * 0.25f;
    const size_t length = 64 + random() % 512;
    for (size_t i = 0; i < length; ++i) bytes.append(reinterpret_cast<const char*>(&value), 4);
  }
  for (int i = 0; i < 1000; ++i) bytes.push_back(static_cast<char>(random()));
  return bytes;
}

TEST_CASE("zstd: frames round-trip, and the zstd tool reads ours and we read its", "[util]") {
  const std::string bytes = FieldLikeBytes();
  const std::string frame = ZstdCompress(bytes, 3);
  CHECK(frame.size() * 10 < bytes.size());
  CHECK(ZstdDecompress(frame, "field", bytes.size()) == bytes);
  CHECK(ZstdCompress(bytes, 3) == frame);  // the same bytes and level, the same frame
  CHECK(ZstdDecompress(ZstdCompress("", 3), "empty", 0).empty());

  testing::TempDir dir;
  WriteFileAtomically(dir.File("ours.zst"), frame);
  WriteFileAtomically(dir.File("raw"), bytes);
  std::string output;
  REQUIRE(testing::RunCommand("zstd -q -d -c " + dir.File("ours.zst") + " > " + dir.File("back"),
                              &output) == 0);
  CHECK(ReadFile(dir.File("back")) == bytes);
  REQUIRE(testing::RunCommand("zstd -q -19 -c " + dir.File("raw") + " > " + dir.File("theirs.zst"),
                              &output) == 0);
  CHECK(ZstdDecompress(ReadFile(dir.File("theirs.zst")), "theirs", bytes.size()) == bytes);
  // From a pipe the tool cannot know the size, so the frame does not declare it: refused, as
  // a reader could not bound its allocation.
  REQUIRE(testing::RunCommand(
              "cat " + dir.File("raw") + " | zstd -q -c > " + dir.File("unsized.zst"), &output) ==
          0);
  CHECK_THROWS_WITH(ZstdDecompress(ReadFile(dir.File("unsized.zst")), "unsized", bytes.size()),
                    Catch::Contains("unsized") && Catch::Contains("does not declare"));
}

TEST_CASE("zstd: hostile frames are refused naming what was read", "[util]") {
  const std::string bytes = FieldLikeBytes();
  const std::string frame = ZstdCompress(bytes, 3);
  CHECK_THROWS_WITH(ZstdDecompress(frame, "m.npy.zst", bytes.size() - 1),
                    Catch::Contains("m.npy.zst") && Catch::Contains("more than"));
  CHECK_THROWS_WITH(ZstdDecompress("plain bytes", "m.npy.zst", 1 << 20),
                    Catch::Contains("not a zstd frame"));
  CHECK_THROWS_WITH(ZstdDecompress(frame.substr(0, frame.size() / 2), "m.npy.zst", bytes.size()),
                    Catch::Contains("m.npy.zst") && Catch::Contains("corrupt"));
  std::string flipped = frame;
  flipped[frame.size() / 2] = static_cast<char>(flipped[frame.size() / 2] ^ 0x5a);
  try {  // a flipped bit in the payload is an error or other bytes, never a crash
    CHECK(ZstdDecompress(flipped, "m.npy.zst", bytes.size()) != bytes);
  } catch (const ParseError& error) {
    CHECK_THAT(error.what(), Catch::Contains("m.npy.zst"));
  }
}

}  // namespace
}  // namespace nbv

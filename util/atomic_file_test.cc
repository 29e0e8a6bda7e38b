// SPDX-License-Identifier: Apache-2.0
#include "util/atomic_file.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>

#include "tests/support/temp_dir.h"
#include "util/line_reader.h"

namespace nbv {
namespace {

TEST_CASE("AtomicFile: nothing visible until Commit, nothing left on failure", "[util]") {
  testing::TempDir dir;
  const std::string path = dir.File("out.txt");
  try {
    AtomicFile file(path);
    file.Write("partial");
    throw std::runtime_error("simulated failure");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK(std::filesystem::is_empty(dir.path()));

  AtomicFile file(path);
  file.Write("complete\n");
  CHECK_FALSE(std::filesystem::exists(path));
  file.Commit();
  CHECK(ReadFile(path) == "complete\n");
}

TEST_CASE("AtomicFile: gzip output is deterministic and readable", "[util]") {
  testing::TempDir dir;
  WriteFileAtomically(dir.File("a.gz"), "line one\nline two\n", true);
  WriteFileAtomically(dir.File("b.gz"), "line one\nline two\n", true);
  CHECK(ReadFile(dir.File("a.gz")) == ReadFile(dir.File("b.gz")));
  LineReader reader(dir.File("a.gz"));
  std::string line;
  REQUIRE(reader.Next(&line));
  CHECK(line == "line one");
  REQUIRE(reader.Next(&line));
  CHECK(line == "line two");
  CHECK_FALSE(reader.Next(&line));
}

}  // namespace
}  // namespace nbv

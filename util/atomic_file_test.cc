// SPDX-License-Identifier: Apache-2.0
#include "util/atomic_file.h"

#include <sys/stat.h>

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

TEST_CASE("AtomicFile: a device, directory or pipe in the way is refused, not replaced", "[util]") {
  // `--out /dev/null` as root used to rename the output over the device. A directory and a pipe
  // stand in for it here, so that a regression cannot break the machine's /dev/null.
  testing::TempDir dir;
  std::filesystem::create_directory(dir.File("a_directory"));
  REQUIRE(::mkfifo(dir.File("a_pipe").c_str(), 0600) == 0);
  for (const std::string name : {"a_directory", "a_pipe"}) {
    CHECK_THROWS_WITH(WriteFileAtomically(dir.File(name), "x"),
                      Catch::Contains(name + ": exists and is not a regular file"));
  }
  CHECK(std::filesystem::is_directory(dir.File("a_directory")));
  CHECK(std::filesystem::is_fifo(dir.File("a_pipe")));
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 2);  // no temporary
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

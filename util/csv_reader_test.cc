// SPDX-License-Identifier: Apache-2.0
#include "util/csv_reader.h"

#include <catch2/catch.hpp>

#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv {
namespace {

using testing::TempDir;
using testing::WriteText;

TEST_CASE("CsvReader: columns by name, any order, extras ignored", "[util]") {
  TempDir dir;
  for (const std::string name : {"t.csv", "t.csv.gz"}) {
    WriteText(dir.File(name), "b,extra,a\n2.5,x,7\n\n-1e-3,y,+8\n");
    CsvReader csv(dir.File(name));
    const int a = csv.RequireColumn("a");
    const int b = csv.RequireColumn("b");
    CHECK(csv.Column("missing") == CsvReader::kAbsent);
    REQUIRE(csv.Next());
    CHECK(csv.Int64(a) == 7);
    CHECK(csv.Double(b) == 2.5);
    REQUIRE(csv.Next());
    CHECK(csv.line_number() == 4);
    CHECK(csv.Int64(a) == 8);
    CHECK(csv.Double(b) == -1e-3);
    CHECK_FALSE(csv.Next());
  }
}

TEST_CASE("CsvReader: errors name file, line and column", "[util]") {
  TempDir dir;
  WriteText(dir.File("bad.csv"), "a,b\n1,2\n3,abc\n");
  CsvReader csv(dir.File("bad.csv"));
  const int b = csv.RequireColumn("b");
  REQUIRE(csv.Next());
  REQUIRE(csv.Next());
  try {
    csv.Double(b);
    FAIL("expected ParseError");
  } catch (const ParseError& error) {
    CHECK(error.line() == 3);
    CHECK(std::string(error.what()).find("bad.csv:3: column 'b': not a number: 'abc'") !=
          std::string::npos);
  }
  CHECK_THROWS_WITH(csv.RequireColumn("zz"), Catch::Contains("missing required column 'zz'"));
}

TEST_CASE("CsvReader: empty file, short row, optional fields", "[util]") {
  TempDir dir;
  WriteText(dir.File("empty.csv"), "");
  CHECK_THROWS_WITH(CsvReader(dir.File("empty.csv")), Catch::Contains("empty file"));
  CHECK_THROWS_WITH(CsvReader(dir.File("nope.csv")), Catch::Contains("cannot open"));

  WriteText(dir.File("short.csv"), "a,b,c\n1,,\n1\n");
  CsvReader csv(dir.File("short.csv"));
  REQUIRE(csv.Next());
  CHECK_FALSE(csv.OptionalDouble(csv.Column("b")).has_value());
  CHECK_FALSE(csv.OptionalDouble(CsvReader::kAbsent).has_value());
  REQUIRE(csv.Next());
  CHECK_THROWS_WITH(csv.Double(2), Catch::Contains("short.csv:3"));
}

TEST_CASE("LineReader: a truncated gzip stream is an error, not a short file", "[util]") {
  TempDir dir;
  std::string text = "uid,x\n";
  for (int i = 0; i < 20000; ++i) text += std::to_string(i) + "," + std::to_string(i * 0.5) + "\n";
  WriteText(dir.File("full.csv.gz"), text);
  std::string bytes = ReadFile(dir.File("full.csv.gz"));
  REQUIRE(bytes.size() > 1000);
  WriteText(dir.File("cut.csv"), bytes.substr(0, bytes.size() / 2));  // plain name, gzip bytes
  CsvReader csv(dir.File("cut.csv"));
  auto read_all = [&] {
    while (csv.Next()) {
    }
  };
  CHECK_THROWS_WITH(read_all(), Catch::Contains("truncated"));
}

TEST_CASE("ParseDouble and ParseInt64 reject partial numbers", "[util]") {
  CHECK(ParseDouble(" 1.5 ").value() == 1.5);
  CHECK_FALSE(ParseDouble("1.5x").has_value());
  CHECK_FALSE(ParseDouble("").has_value());
  CHECK(ParseInt64("-42").value() == -42);
  CHECK_FALSE(ParseInt64("4.2").has_value());
  CHECK_FALSE(ParseUInt64("-1").has_value());
}

TEST_CASE("SplitList keeps the non-empty items in order", "[util]") {
  CHECK(SplitList("a,b,,c,") == std::vector<std::string>{"a", "b", "c"});
  CHECK(SplitList("") == std::vector<std::string>{});
  CHECK(SplitList("x") == std::vector<std::string>{"x"});
  CHECK(SplitList("a:b", ':') == std::vector<std::string>{"a", "b"});
}

}  // namespace
}  // namespace nbv

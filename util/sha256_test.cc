// SPDX-License-Identifier: Apache-2.0
#include "util/sha256.h"

#include <catch2/catch.hpp>

#include "tests/support/temp_dir.h"

namespace nbv {
namespace {

TEST_CASE("Sha256: FIPS 180-2 test vectors, incremental and files", "[util]") {
  CHECK(Sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(Sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  Sha256 incremental;
  incremental.Update("ab");
  incremental.Update("c");
  CHECK(incremental.HexDigest() == Sha256Hex("abc"));
  testing::TempDir dir;
  testing::WriteText(dir.File("f.txt"), "abc");
  CHECK(Sha256OfFile(dir.File("f.txt")) == Sha256Hex("abc"));
  CHECK_THROWS(Sha256OfFile(dir.File("missing")));
}

}  // namespace
}  // namespace nbv

// SPDX-License-Identifier: Apache-2.0
#include "util/npy.h"

#include <catch2/catch.hpp>
#include <cstring>

#include "util/errors.h"

namespace nbv {
namespace {

TEST_CASE("Npy: header layout, alignment and round trip", "[util]") {
  const std::vector<float> values = {1.5f, -2.0f, 3.25f, 0.0f, 5.0f, 6.0f};
  const std::string bytes = NpyBytes<float>({2, 3}, values);
  CHECK(bytes.compare(0, 8, std::string("\x93NUMPY\x01\x00", 8)) == 0);
  const size_t header_length =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  CHECK((10 + header_length) % 64 == 0);
  CHECK(bytes.find("{'descr': '<f4', 'fortran_order': False, 'shape': (2,3), }") !=
        std::string::npos);
  const NpyArray array = ParseNpy(bytes, "x.npy");
  CHECK(array.descriptor == "<f4");
  CHECK(array.shape == std::vector<int64_t>{2, 3});
  std::vector<float> read(6);
  std::memcpy(read.data(), array.data.data(), 24);
  CHECK(read == values);
  CHECK(ParseNpy(NpyBytes<int64_t>({1}, std::vector<int64_t>{7}), "y").shape ==
        std::vector<int64_t>{1});
  CHECK(NpyBytes<int64_t>({1}, std::vector<int64_t>{7}).find("'shape': (1,)") != std::string::npos);
  CHECK_THROWS_WITH(ParseNpy(bytes.substr(0, bytes.size() - 4), "cut.npy"),
                    Catch::Contains("cut.npy") && Catch::Contains("does not match"));
  CHECK_THROWS_WITH(ParseNpy("garbage", "g.npy"), Catch::Contains("not a .npy"));
}

TEST_CASE("Npy: a shape that is not plain integers, or larger than the data, is refused",
          "[util]") {
  // Found by fuzz/ (nbv_fuzz_npy): "(abc,)" escaped as std::invalid_argument, and dimensions whose
  // product overflows int64 were undefined behaviour.
  const auto npy = [](const std::string& shape, size_t data_bytes) {
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
    header.resize(118, ' ');
    header += '\n';
    std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
    bytes += static_cast<char>(header.size() & 0xFF);
    bytes += static_cast<char>(header.size() >> 8);
    return bytes + header + std::string(data_bytes, '\0');
  };
  CHECK(ParseNpy(npy("(2,3)", 24), "ok.npy").shape == std::vector<int64_t>{2, 3});
  CHECK_THROWS_WITH(ParseNpy(npy("(abc,)", 4), "letters.npy"),
                    Catch::Contains("letters.npy") && Catch::Contains("bad .npy shape"));
  CHECK_THROWS_WITH(ParseNpy(npy("(-1,)", 4), "negative.npy"), Catch::Contains("bad .npy shape"));
  CHECK_THROWS_WITH(ParseNpy(npy("(4294967296,4294967296,4)", 4), "huge.npy"),
                    Catch::Contains("larger than the data"));
}

}  // namespace
}  // namespace nbv

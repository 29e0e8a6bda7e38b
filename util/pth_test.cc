// SPDX-License-Identifier: Apache-2.0
// .pth files written by Debian's python3-torch (torch.save), read back without LibTorch.
#include "util/pth.h"

#include <catch2/catch.hpp>

#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv {
namespace {

using testing::TempDir;

// Runs a Python snippet with `out` bound to the directory; the snippet saves tensors there.
void RunTorch(const std::string& out, const std::string& code) {
  std::string output;
  const std::string script = "import torch, io, zipfile\nout = '" + out + "'\n" + code;
  WriteFileAtomically(out + "/make.py", script);
  REQUIRE(testing::RunCommand("/usr/bin/python3 " + out + "/make.py", &output) == 0);
}

TEST_CASE("ParsePth: tensors saved by torch.save read back with dtype, shape and values",
          "[util]") {
  TempDir dir;
  RunTorch(dir.path(), R"(
torch.save(torch.arange(24, dtype=torch.float32).reshape(2, 3, 4), out + '/f4.pth')
torch.save(torch.tensor([1, -2, 3000000000], dtype=torch.int64), out + '/i8.pth')
torch.save(torch.arange(15, dtype=torch.float64) / 7, out + '/f8.pth')
torch.save(torch.zeros(0, 3), out + '/empty.pth')
base = torch.arange(12, dtype=torch.float32).reshape(3, 4)
torch.save(base.t(), out + '/transposed.pth')   # strides (1, 4) over the whole storage
torch.save(base[1:], out + '/offset.pth')      # storage offset 4
torch.save(torch.tensor([True, False]), out + '/bool.pth')
torch.save(torch.tensor(float('nan')), out + '/scalar.pth')
)");
  const NpyArray f4 = ParsePth(ReadFile(dir.File("f4.pth")), "f4.pth");
  CHECK(f4.descriptor == "<f4");
  CHECK(f4.shape == std::vector<int64_t>{2, 3, 4});
  const std::vector<float> values = NpyValues<float>(f4, "f4");
  REQUIRE(values.size() == 24);
  CHECK(values[23] == 23.0f);
  CHECK(NpyValues<int64_t>(ParsePth(ReadFile(dir.File("i8.pth")), "i8"), "i8") ==
        std::vector<int64_t>{1, -2, 3000000000});
  const std::vector<double> f8 = NpyValues<double>(ParsePth(ReadFile(dir.File("f8.pth")), ""), "");
  REQUIRE(f8.size() == 15);
  CHECK(f8[3] == 3.0 / 7.0);
  const NpyArray empty = ParsePth(ReadFile(dir.File("empty.pth")), "empty");
  CHECK(empty.shape == std::vector<int64_t>{0, 3});
  CHECK(empty.data.empty());
  const NpyArray transposed = ParsePth(ReadFile(dir.File("transposed.pth")), "t");
  CHECK(transposed.shape == std::vector<int64_t>{4, 3});
  CHECK(NpyValues<float>(transposed, "t") ==
        std::vector<float>{0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11});
  CHECK(NpyValues<float>(ParsePth(ReadFile(dir.File("offset.pth")), "o"), "o") ==
        std::vector<float>{4, 5, 6, 7, 8, 9, 10, 11});
  const NpyArray flags = ParsePth(ReadFile(dir.File("bool.pth")), "b");
  CHECK(flags.descriptor == "|b1");
  CHECK(flags.data == std::string("\x01\x00", 2));
  CHECK(ParsePth(ReadFile(dir.File("scalar.pth")), "s").shape.empty());
}

TEST_CASE("ParsePth: what is not one tensor saved by torch.save is refused, naming the input",
          "[util]") {
  TempDir dir;
  RunTorch(dir.path(), R"(
torch.save({'a': torch.zeros(2)}, out + '/dict.pth')
torch.save([1, 2], out + '/list.pth')
torch.save(torch.zeros(1).expand(1000000), out + '/expanded.pth')  # 4 bytes stored, 4 MB as a view
buffer = io.BytesIO()
torch.save(torch.zeros(100), buffer)
data = buffer.getvalue()
open(out + '/truncated.pth', 'wb').write(data[: len(data) // 2])
source = zipfile.ZipFile(io.BytesIO(data))
with zipfile.ZipFile(out + '/deflated.pth', 'w', zipfile.ZIP_DEFLATED) as z:
    for name in source.namelist():
        z.writestr(name, source.read(name))
)");
  for (const char* name :
       {"dict.pth", "list.pth", "truncated.pth", "deflated.pth", "expanded.pth"}) {
    INFO(name);
    CHECK_THROWS_AS(ParsePth(ReadFile(dir.File(name)), std::string("shard.tar:key.") + name),
                    ParseError);
    CHECK_THROWS_WITH(ParsePth(ReadFile(dir.File(name)), std::string("shard.tar:key.") + name),
                      Catch::Contains(std::string("shard.tar:key.") + name));
  }
  CHECK_THROWS_WITH(ParsePth(ReadFile(dir.File("deflated.pth")), "x"),
                    Catch::Contains("compressed"));
  CHECK_THROWS_AS(ParsePth("not a zip at all", "junk"), ParseError);
  // What a tensor allocates is bounded by the bytes stored: an expanded view is refused.
  CHECK_THROWS_WITH(ParsePth(ReadFile(dir.File("expanded.pth")), "x"),
                    Catch::Contains("more elements than its storage"));
  // A float tensor is not read as int64: the dtype is checked by NpyValues.
  std::string bytes;
  RunTorch(dir.path(), "torch.save(torch.zeros(3), out + '/f.pth')\n");
  CHECK_THROWS_AS(NpyValues<int64_t>(ParsePth(ReadFile(dir.File("f.pth")), "f"), "f"), ParseError);
}

}  // namespace
}  // namespace nbv

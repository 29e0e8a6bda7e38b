// SPDX-License-Identifier: Apache-2.0
#include "components/runtime/snippet_join.h"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

namespace nbv::components {
namespace {

struct Snippet {
  int frames = 0;
};
struct Labels {
  std::string text;
};

TEST_CASE("SnippetJoin hands out each snippet once all its parts arrived", "[components]") {
  SnippetJoin<Snippet, Labels> join;
  std::vector<std::string> seen;
  auto consume = [&](const SnippetKey& key, Snippet& snippet, Labels& labels) {
    seen.push_back(key.first + "/" + std::to_string(key.second) + ":" +
                   std::to_string(snippet.frames) + ":" + labels.text);
  };
  join.Set({"a", 2}, Labels{"late"});
  join.Set({"a", 1}, Snippet{20});
  CHECK(join.TakeComplete(consume) == 0);  // neither is complete
  join.Set({"a", 2}, Snippet{20});
  join.Set({"a", 1}, Labels{"first"});
  join.Set({"a", 1}, Labels{"replaced"});  // keep-last: a part sent again replaces the earlier
  CHECK(join.TakeComplete(consume) == 2);
  CHECK(seen == std::vector<std::string>{"a/1:20:replaced", "a/2:20:late"});  // key order
  CHECK(join.size() == 0);
  CHECK(join.TakeComplete(consume) == 0);  // handed out once
}

TEST_CASE("SnippetJoin waits for the ready condition, forgets erased keys, stops early",
          "[components]") {
  SnippetJoin<Snippet> join;
  int taken = 0;
  auto consume = [&](const SnippetKey&, Snippet&) { ++taken; };
  join.Set({"scene", 0}, Snippet{});
  join.Set({"scene", 1}, Snippet{});
  join.Set({"other", 0}, Snippet{});
  join.Erase({"other", 0});
  CHECK_FALSE(join.Contains({"other", 0}));
  bool mesh_arrived = false;
  CHECK(join.TakeComplete(consume, [&](const SnippetKey&) { return mesh_arrived; }) == 0);
  mesh_arrived = true;
  CHECK(join.TakeComplete(
            consume, [&](const SnippetKey&) { return mesh_arrived; }, [] { return true; }) ==
        1);  // stopped after the first
  CHECK(join.Contains({"scene", 1}));
  CHECK(join.TakeComplete(consume) == 1);
  CHECK(taken == 2);
}

TEST_CASE("MeshMismatch: the parts of a snippet must name one mesh; unnamed parts are not compared",
          "[components]") {
  const SnippetKey key{"5", 2};
  const std::string a(64, 'a'), b(64, 'b');
  CHECK(MeshMismatch(key, {{"snippet", a}, {"candidate set", a}, {"mesh", a}}).empty());
  CHECK(MeshMismatch(key, {{"snippet", ""}, {"candidate set", a}, {"mesh", a}}).empty());
  CHECK(MeshMismatch(key, {{"snippet", ""}, {"mesh", ""}}).empty());
  const std::string why = MeshMismatch(key, {{"snippet", a}, {"candidate set", ""}, {"mesh", b}});
  CHECK(why.find("5/2: refused") == 0);
  CHECK(why.find("the snippet is of a scene with mesh aaaaaaaaaaaa") != std::string::npos);
  CHECK(why.find("the mesh of one with mesh bbbbbbbbbbbb") != std::string::npos);
  CHECK(why.find("two scenes share the id '5'") != std::string::npos);
  CHECK_FALSE(MeshMismatch(key, {{"snippet", a}, {"candidate set", a}, {"mesh", b}}).empty());
}

}  // namespace
}  // namespace nbv::components

// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/worker_pool.h"

#include <unistd.h>

#include <catch2/catch.hpp>

namespace nbv::components {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

std::vector<SnippetKey> Keys() {
  std::vector<SnippetKey> keys;
  for (const char* scene : {"1", "2", "scene_000107"}) {
    for (int id = 0; id < 400; ++id) keys.emplace_back(scene, id * 5);
  }
  return keys;
}

TEST_CASE("WorkerPool: every snippet has exactly one owner among agreeing workers",
          "[components]") {
  const auto t0 = WorkerPool::Clock::now();
  WorkerPool alone("a");
  for (const SnippetKey& key : Keys()) CHECK(alone.Owns(key));

  // Three workers that have seen each other's leases agree on every owner.
  std::vector<WorkerPool> pools;
  for (const char* self : {"a", "b", "c"}) {
    pools.emplace_back(self);
    for (const char* other : {"a", "b", "c"}) pools.back().Renew(other, seconds(3), t0);
  }
  CHECK(pools[0].Members() == std::vector<std::string>{"a", "b", "c"});
  std::map<std::string, int> share;
  for (const SnippetKey& key : Keys()) {
    int owners = 0;
    for (const WorkerPool& pool : pools) owners += pool.Owns(key) ? 1 : 0;
    CHECK(owners == 1);
    CHECK(pools[1].Owner(key) == pools[2].Owner(key));
    ++share[pools[0].Owner(key)];
  }
  for (const auto& [worker, count] : share) {  // 1200 keys: about 400 each
    INFO(worker);
    CHECK(count > 300);
    CHECK(count < 500);
  }
}

TEST_CASE("WorkerPool: a lapsed lease hands its snippets to the others, and only those",
          "[components]") {
  const auto t0 = WorkerPool::Clock::now();
  WorkerPool pool("a");
  pool.Renew("b", seconds(3), t0);
  pool.Renew("c", seconds(3), t0);
  std::map<SnippetKey, std::string> before;
  for (const SnippetKey& key : Keys()) before[key] = pool.Owner(key);

  pool.Renew("b", seconds(3), t0 + seconds(2));
  CHECK(pool.Expire(t0 + milliseconds(2500)).empty());
  CHECK(pool.Expire(t0 + milliseconds(3500)) == std::vector<std::string>{"c"});  // b renewed
  CHECK(pool.Members() == std::vector<std::string>{"a", "b"});
  CHECK(pool.size() == 2);
  int moved = 0;
  for (const SnippetKey& key : Keys()) {
    if (before[key] == "c") {
      CHECK(pool.Owner(key) != "c");
      ++moved;
    } else {
      CHECK(pool.Owner(key) == before[key]);  // a and b keep what they had
    }
  }
  CHECK(moved > 0);

  // A worker that leaves cleanly is gone at once; its own lease never lapses for a worker.
  pool.Remove("b");
  CHECK(pool.Expire(t0 + seconds(3600)).empty());
  for (const SnippetKey& key : Keys()) CHECK(pool.Owns(key));
  pool.Renew("a", seconds(1), t0);  // a renewal of its own lease read back changes nothing
  CHECK(pool.Members() == std::vector<std::string>{"a"});
}

TEST_CASE("Worker ids tell apart two workers of one node name", "[components]") {
  const std::string name = HostQualifiedName("mesh_oracle");
  CHECK(name.rfind("mesh_oracle@", 0) == 0);
  CHECK(name.find(":" + std::to_string(getpid())) ==
        name.size() - std::to_string(getpid()).size() - 1);
  const std::string first = UniqueWorkerId(name);
  CHECK(first.rfind(name + "#", 0) == 0);
  CHECK(first != UniqueWorkerId(name));
}

}  // namespace
}  // namespace nbv::components

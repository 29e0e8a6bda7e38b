// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/worker_pool.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "util/random.h"

namespace nbv::components {
namespace {

uint64_t RendezvousHash(const std::string& worker, const SnippetKey& key) {
  return DeriveSeed(HashString(worker) ^ DeriveSeed(HashString(key.first), 0),
                    static_cast<uint64_t>(static_cast<uint32_t>(key.second)));
}

}  // namespace

WorkerPool::WorkerPool(std::string self) : self_(std::move(self)) {}

void WorkerPool::Renew(const std::string& worker,
                       std::chrono::milliseconds lease,
                       Clock::time_point now) {
  if (worker == self_) return;
  others_[worker] = Lease{lease, now};
}

void WorkerPool::Remove(const std::string& worker) { others_.erase(worker); }

std::vector<std::string> WorkerPool::Expire(Clock::time_point now) {
  std::vector<std::string> lapsed;
  for (auto it = others_.begin(); it != others_.end();) {
    if (now - it->second.renewed > it->second.duration) {
      lapsed.push_back(it->first);
      it = others_.erase(it);
    } else {
      ++it;
    }
  }
  return lapsed;
}

const std::string& WorkerPool::Owner(const SnippetKey& key) const {
  const std::string* best = &self_;
  uint64_t best_hash = RendezvousHash(self_, key);
  for (const auto& [worker, lease] : others_) {
    const uint64_t hash = RendezvousHash(worker, key);
    if (hash > best_hash || (hash == best_hash && worker < *best)) {
      best = &worker;
      best_hash = hash;
    }
  }
  return *best;
}

std::vector<std::string> WorkerPool::Members() const {
  std::vector<std::string> members;
  for (const auto& [worker, lease] : others_) members.push_back(worker);
  members.insert(std::lower_bound(members.begin(), members.end(), self_), self_);
  return members;
}

std::string HostQualifiedName(const std::string& node_name) {
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) std::snprintf(host, sizeof(host), "unknown");
  return node_name + "@" + host + ":" + std::to_string(getpid());
}

std::string UniqueWorkerId(const std::string& name) {
  char nonce[16];
  std::snprintf(nonce, sizeof(nonce), "%08x", static_cast<unsigned>(std::random_device{}()));
  return name + "#" + nonce;
}

}  // namespace nbv::components

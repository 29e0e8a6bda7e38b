// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "components/runtime/snippet_key.h"

namespace nbv::components {

// How labeling workers (mesh_oracle) share the snippets without a coordinator, and survive losing
// one: every worker renews a lease on nbv/workers several times per lease; each worker keeps the
// set of leases it has seen renewed in time, and a snippet belongs to the member with the highest
// rendezvous hash of (worker, snippet key). When a worker dies or is cut off, its renewals stop,
// its lease lapses everywhere, and its snippets go to the members with the next highest hash; the
// others keep theirs. Views of the membership can disagree for up to one lease (a worker joining,
// a lapse seen at slightly different times, a partition): then a snippet may be labeled twice,
// never zero times for longer than a lease. Labels are deterministic and the store keeps a key
// once, so a second labeling costs time only. Times are each worker's own steady clock: nothing
// depends on clocks agreeing across hosts.
class WorkerPool {
 public:
  using Clock = std::chrono::steady_clock;

  // `self` must be unique among all workers (UniqueWorkerId); its own lease never lapses here.
  explicit WorkerPool(std::string self);

  const std::string& self() const { return self_; }
  // A renewal of `worker`'s lease received at `now`.
  void Renew(const std::string& worker, std::chrono::milliseconds lease, Clock::time_point now);
  // `worker` left (its instance was disposed, or it has no writer any more).
  void Remove(const std::string& worker);
  // Forgets the leases not renewed within their duration before `now`; returns who they were.
  std::vector<std::string> Expire(Clock::time_point now);

  // The member that labels `key`: highest rendezvous hash, ties (impossible in practice) to the
  // smaller id.
  const std::string& Owner(const SnippetKey& key) const;
  bool Owns(const SnippetKey& key) const { return Owner(key) == self_; }
  // Every member, self included, in id order.
  std::vector<std::string> Members() const;
  size_t size() const { return others_.size() + 1; }

 private:
  struct Lease {
    std::chrono::milliseconds duration;
    Clock::time_point renewed;
  };
  std::string self_;
  std::map<std::string, Lease> others_;
};

// "<node>@<host>:<pid>": a node's name that tells apart its instances on one host and across hosts.
std::string HostQualifiedName(const std::string& node_name);
// "<name>#<random nonce>": unique even between processes of one name (two hosts of one host name,
// a name set by hand on several workers).
std::string UniqueWorkerId(const std::string& name);

}  // namespace nbv::components

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

#include "components/runtime/snippet_key.h"

namespace nbv::components {

// The keyed join of the pipeline: the parts of one snippet (snippet, candidate set, labels,
// scores, ...) arrive on different topics in any order; the join keeps what has arrived per key
// and hands each snippet out once all its parts are there. Parts are distinct types, stored by
// value; a part that arrives again replaces the earlier one (keep-last, as the topics' QoS).
template <typename... Parts>
class SnippetJoin {
 public:
  template <typename Part>
  void Set(const SnippetKey& key, Part part) {
    std::get<std::unique_ptr<Part>>(pending_[key]) = std::make_unique<Part>(std::move(part));
  }
  // Forgets whatever arrived for `key` (the snippet was disposed).
  void Erase(const SnippetKey& key) { pending_.erase(key); }
  // True if some part of `key` has arrived and the snippet was not handed out yet.
  bool Contains(const SnippetKey& key) const { return pending_.count(key) > 0; }
  size_t size() const { return pending_.size(); }

  // Calls consume(key, const Parts&...) for every complete snippet, in key order, for which
  // `ready(key)` also holds (e.g. its scene's mesh has arrived; empty: always), and forgets it.
  // Stops early when `stop()` returns true after a consume. Returns how many were consumed.
  template <typename Consume>
  size_t TakeComplete(const Consume& consume,
                      const std::function<bool(const SnippetKey&)>& ready = {},
                      const std::function<bool()>& stop = {}) {
    size_t taken = 0;
    for (auto it = pending_.begin(); it != pending_.end();) {
      const bool complete =
          std::apply([](const auto&... part) { return (... && bool(part)); }, it->second);
      if (!complete || (ready && !ready(it->first))) {
        ++it;
        continue;
      }
      std::apply([&](const auto&... part) { consume(it->first, *part...); }, it->second);
      it = pending_.erase(it);
      ++taken;
      if (stop && stop()) break;
    }
    return taken;
  }

 private:
  std::map<SnippetKey, std::tuple<std::unique_ptr<Parts>...>> pending_;
};

}  // namespace nbv::components

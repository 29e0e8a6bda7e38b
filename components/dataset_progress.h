// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>

#include "nbv.h"

namespace nbv::components {

// What the workers know of the datasets being replayed (nbv/dataset, keyed by source): once every
// replay that announced itself reports its dataset complete, every snippet has been stored or
// reported, so a worker with nothing left to do may exit instead of lingering as an orphan.
class DatasetProgress {
 public:
  void Update(const nbv_msg_Dataset& msg) { complete_[msg.source] = msg.complete; }
  bool AllComplete() const {
    if (complete_.empty()) return false;
    for (const auto& [source, complete] : complete_) {
      if (!complete) return false;
    }
    return true;
  }

 private:
  std::map<std::string, bool> complete_;
};

}  // namespace nbv::components

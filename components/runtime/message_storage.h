// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "nbv.h"  // idlc-generated C types

namespace nbv::components {

// Outgoing IDL messages point into memory owned by the Outgoing wrapper (sequences with
// _release = false), so no DDS allocation is needed and the message stays valid as long as the
// wrapper.
class MessageStorage {
 public:
  template <typename Sequence, typename T>
  void Set(Sequence* sequence, std::vector<T> values) {
    auto owned = std::make_shared<std::vector<T>>(std::move(values));
    sequence->_buffer = owned->data();
    sequence->_length = sequence->_maximum = static_cast<uint32_t>(owned->size());
    sequence->_release = false;
    keep_.push_back(owned);
  }
  void Bools(dds_sequence_bool* sequence, const std::vector<bool>& values);
  char* String(const std::string& text);
  void Strings(dds_sequence_string* sequence, const std::vector<std::string>& texts);

 private:
  std::deque<std::shared_ptr<void>> keep_;
};

template <typename Message>
struct Outgoing {
  Message msg{};
  MessageStorage storage;
};

// The wall clock of headers, ns since the epoch: comparable between processes of one host (a
// latency from a sample's stamp to now).
int64_t WallClockNs();

// Sets header fields: `source` names the writer's node, `seq` counts that writer's samples from 1
// (components::Publisher does both); the stamp is WallClockNs().
void FillHeader(nbv_msgs_msg_dds__Header_* header,
                MessageStorage* storage,
                const std::string& source,
                uint64_t seq);

}  // namespace nbv::components

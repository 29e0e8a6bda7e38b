// SPDX-License-Identifier: Apache-2.0
#include "components/runtime/message_storage.h"

#include <algorithm>
#include <chrono>

namespace nbv::components {

char* MessageStorage::String(const std::string& text) {
  auto owned = std::make_shared<std::string>(text);
  keep_.push_back(owned);
  return owned->data();
}

void MessageStorage::Bools(dds_sequence_bool* sequence, const std::vector<bool>& values) {
  auto owned = std::shared_ptr<bool[]>(new bool[std::max<size_t>(1, values.size())]);
  std::copy(values.begin(), values.end(), owned.get());
  sequence->_buffer = owned.get();
  sequence->_length = sequence->_maximum = static_cast<uint32_t>(values.size());
  sequence->_release = false;
  keep_.push_back(owned);
}

void MessageStorage::Strings(dds_sequence_string* sequence, const std::vector<std::string>& texts) {
  std::vector<char*> pointers;
  for (const std::string& text : texts) pointers.push_back(String(text));
  Set(sequence, pointers);
}

void FillHeader(nbv_msgs_msg_dds__Header_* header,
                MessageStorage* storage,
                const std::string& source,
                uint64_t seq) {
  header->source = storage->String(source);
  header->seq = seq;
  header->stamp_ns = WallClockNs();
}

int64_t WallClockNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace nbv::components

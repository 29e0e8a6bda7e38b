// SPDX-License-Identifier: Apache-2.0
#include "store/sample.h"

#include <cstdio>

#include "store/sample_schema.h"
#include "util/errors.h"
#include "util/zstd_codec.h"

namespace nbv::store {

Sample CompressMembers(Sample sample, StoreCompression compression) {
  if (compression == StoreCompression::kNone) return sample;
  for (const FieldSpec& field : SampleFields()) {
    if (!IsCompressedBlock(field.block)) continue;
    const auto member = sample.members.find(sample.key + "." + field.name + ".npy");
    if (member == sample.members.end()) continue;
    sample.members[member->first + ".zst"] = ZstdCompress(member->second, kStoreZstdLevel);
    sample.members.erase(member);
  }
  return sample;
}

std::optional<std::string> NpyMemberBytes(const std::map<std::string, std::string>& members,
                                          const std::string& field,
                                          const std::string& where) {
  if (const auto plain = members.find(field + ".npy"); plain != members.end()) return plain->second;
  const auto compressed = members.find(field + ".npy.zst");
  if (compressed == members.end()) return std::nullopt;
  return ZstdDecompress(
      compressed->second, where + "." + compressed->first, kMaxDecompressedMemberBytes);
}

std::string SampleKey(const std::string& scene_id, int snippet_id) {
  if (scene_id.empty() || scene_id.find_first_of("./ \t\n") != std::string::npos) {
    throw ConfigError("scene id '" + scene_id + "' cannot be a store key (no '.', '/' or spaces)");
  }
  char suffix[16];
  std::snprintf(suffix, sizeof(suffix), "_%06d", snippet_id);
  return scene_id + suffix;
}

}  // namespace nbv::store

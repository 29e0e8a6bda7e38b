// SPDX-License-Identifier: Apache-2.0
#include "store/sample.h"

#include <cstdio>

#include "util/errors.h"
#include "util/zstd_codec.h"

namespace nbv::store {

std::string NpyMemberName(const std::string& field, bool zstd) {
  return field + (zstd ? ".npy.zst" : ".npy");
}

bool StoredAsZstd(const FieldSpec& field, StoreCompression compression) {
  return compression == StoreCompression::kZstd && IsCompressedBlock(field.block);
}

Sample CompressMembers(Sample sample, StoreCompression compression) {
  for (const FieldSpec& field : SampleFields()) {
    if (!StoredAsZstd(field, compression)) continue;
    const auto member = sample.members.find(sample.key + "." + NpyMemberName(field.name, false));
    if (member == sample.members.end()) continue;
    sample.members[sample.key + "." + NpyMemberName(field.name, true)] =
        ZstdCompress(member->second, kStoreZstdLevel);
    sample.members.erase(member);
  }
  return sample;
}

std::optional<std::string> NpyMemberBytes(const std::map<std::string, std::string>& members,
                                          const std::string& field,
                                          const std::string& where) {
  if (const auto plain = members.find(NpyMemberName(field, false)); plain != members.end())
    return plain->second;
  const auto compressed = members.find(NpyMemberName(field, true));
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

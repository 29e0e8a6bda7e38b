// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nbv {

// One member of an uncompressed tar file.
struct TarMember {
  std::string name;
  // Byte offset of the member's data in the file (memory-mappable), for names of up to 99 bytes
  // (what WriteTar writes); -1 for a longer name, whose data follows an extended header.
  int64_t data_offset = 0;
  int64_t size = 0;
};

// Writes an uncompressed POSIX tar (libarchive, pax_restricted: plain ustar headers for names up
// to 100 bytes) with fixed metadata (mtime 0, uid/gid 0, mode 0644, no user names), so that the
// same members give the same bytes. Atomic and fsynced. Returns the members with their offsets.
std::vector<TarMember> WriteTar(const std::string& path,
                                const std::vector<std::pair<std::string, std::string>>& members);

// Lists a tar file's regular members with the offsets of their data. Throws ParseError naming the
// file for anything that is not a readable tar (truncated, corrupt header).
std::vector<TarMember> ListTar(const std::string& path);

// Reads every member's content (name, bytes), in file order.
std::vector<std::pair<std::string, std::string>> ReadTar(const std::string& path);

}  // namespace nbv

// SPDX-License-Identifier: Apache-2.0
#include "util/tar_io.h"

#include <archive.h>
#include <archive_entry.h>

#include <memory>
#include <stdexcept>

#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv {
namespace {

constexpr int64_t kBlock = 512;

struct ArchiveDeleter {
  void operator()(archive* a) const {
    if (a != nullptr) archive_read_free(a);
  }
};

// Callbacks that let libarchive write into a std::string.
la_ssize_t WriteToString(archive*, void* client, const void* buffer, size_t length) {
  static_cast<std::string*>(client)->append(static_cast<const char*>(buffer), length);
  return static_cast<la_ssize_t>(length);
}

}  // namespace

std::vector<TarMember> WriteTar(const std::string& path,
                                const std::vector<std::pair<std::string, std::string>>& members) {
  std::string bytes;
  archive* writer = archive_write_new();
  archive_write_set_format_pax_restricted(writer);
  archive_write_set_bytes_per_block(writer,
                                    0);  // no padding to 10 KiB records: offsets stay simple
  if (archive_write_open(writer, &bytes, nullptr, WriteToString, nullptr) != ARCHIVE_OK) {
    const std::string message = archive_error_string(writer);
    archive_write_free(writer);
    throw SystemError(path + ": cannot start tar: " + message);
  }
  for (const auto& [name, data] : members) {
    if (name.size() > 99) throw ConfigError("tar member name longer than 99 bytes: " + name);
    archive_entry* entry = archive_entry_new();
    archive_entry_set_pathname(entry, name.c_str());
    archive_entry_set_size(entry, static_cast<la_int64_t>(data.size()));
    archive_entry_set_filetype(entry, AE_IFREG);
    archive_entry_set_perm(entry, 0644);
    archive_entry_set_mtime(entry, 0, 0);
    archive_entry_set_uid(entry, 0);
    archive_entry_set_gid(entry, 0);
    if (archive_write_header(writer, entry) != ARCHIVE_OK ||
        archive_write_data(writer, data.data(), data.size()) !=
            static_cast<la_ssize_t>(data.size())) {
      const std::string message = archive_error_string(writer);
      archive_entry_free(entry);
      archive_write_free(writer);
      throw SystemError(path + ": cannot write tar member " + name + ": " + message);
    }
    archive_entry_free(entry);
  }
  archive_write_close(writer);
  archive_write_free(writer);
  WriteFileAtomically(path, bytes);
  return ListTar(path);
}

namespace {

// Every member of the tar in order: its entry and, with `data`, its bytes as libarchive decodes
// them (which follows PAX and GNU long-name headers; offsets alone do not).
template <typename OnMember>
void ReadMembers(const std::string& path, bool keep_data, const OnMember& on_member) {
  std::unique_ptr<archive, ArchiveDeleter> reader(archive_read_new());
  archive_read_support_format_tar(reader.get());
  if (archive_read_open_filename(reader.get(), path.c_str(), 1 << 16) != ARCHIVE_OK) {
    throw ParseError(path, std::string("cannot open tar: ") + archive_error_string(reader.get()));
  }
  archive_entry* entry = nullptr;
  for (size_t count = 0;; ++count) {
    const int status = archive_read_next_header(reader.get(), &entry);
    if (status == ARCHIVE_EOF) break;
    if (status != ARCHIVE_OK) {
      throw ParseError(path,
                       "corrupt or truncated tar after " + std::to_string(count) +
                           " members: " + archive_error_string(reader.get()));
    }
    TarMember member;
    member.name = archive_entry_pathname(entry);
    member.size = archive_entry_size(entry);
    // A one-block ustar header precedes the data only for names that fit it; a longer name takes
    // an extended header first, and the data is then not at this offset.
    member.data_offset =
        member.name.size() <= 99 ? archive_read_header_position(reader.get()) + kBlock : -1;
    // Read through the data so that truncation inside a member is detected here too.
    std::string data;
    char buffer[1 << 16];
    int64_t read = 0;
    la_ssize_t n = 0;
    while ((n = archive_read_data(reader.get(), buffer, sizeof(buffer))) > 0) {
      read += n;
      if (keep_data) data.append(buffer, static_cast<size_t>(n));
    }
    if (n < 0 || read != member.size) {
      throw ParseError(path,
                       "member " + member.name + " is truncated (" + std::to_string(read) + " of " +
                           std::to_string(member.size) + " bytes)");
    }
    on_member(member, std::move(data));
  }
}

}  // namespace

std::vector<TarMember> ListTar(const std::string& path) {
  std::vector<TarMember> members;
  ReadMembers(
      path, false, [&](const TarMember& member, std::string) { members.push_back(member); });
  return members;
}

std::vector<std::pair<std::string, std::string>> ReadTar(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> members;
  ReadMembers(path, true, [&](const TarMember& member, std::string data) {
    members.push_back({member.name, std::move(data)});
  });
  return members;
}

}  // namespace nbv

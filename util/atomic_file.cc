// SPDX-License-Identifier: Apache-2.0
#include "util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "util/errors.h"

namespace nbv {
namespace {

[[noreturn]] void ThrowIo(const std::string& what, const std::string& path) {
  throw SystemError(path + ": " + what + ": " + std::strerror(errno));
}

void FsyncPath(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) ThrowIo("cannot open for fsync", path);
  const int result = ::fsync(fd);
  ::close(fd);
  if (result != 0) ThrowIo("fsync failed", path);
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path, bool gzip)
    : path_(path), temp_path_(path + ".tmp." + std::to_string(::getpid())), gzip_(gzip) {
  // The rename would replace whatever is there: run as root with `--out /dev/null`, that was the
  // device itself.
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw ConfigError(path +
                      ": exists and is not a regular file (a device, directory or pipe); "
                      "not replacing it");
  if (gzip_) {
    handle_ = gzopen(temp_path_.c_str(), "wb6");
  } else {
    handle_ = std::fopen(temp_path_.c_str(), "wb");
  }
  if (handle_ == nullptr) ThrowIo("cannot create", temp_path_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    Close();
    std::remove(temp_path_.c_str());
  }
}

void AtomicFile::Close() {
  if (handle_ == nullptr) return;
  int result = 0;
  if (gzip_) {
    result = gzclose(static_cast<gzFile>(handle_)) == Z_OK ? 0 : -1;
  } else {
    result = std::fclose(static_cast<FILE*>(handle_));
  }
  handle_ = nullptr;
  if (result != 0 && !committed_) ThrowIo("write failed", temp_path_);
}

void AtomicFile::Write(const void* data, size_t size) {
  if (size == 0) return;
  bool ok = false;
  if (gzip_) {
    ok = gzwrite(static_cast<gzFile>(handle_), data, static_cast<unsigned>(size)) ==
         static_cast<int>(size);
  } else {
    ok = std::fwrite(data, 1, size, static_cast<FILE*>(handle_)) == size;
  }
  if (!ok) ThrowIo("write failed", temp_path_);
}

void AtomicFile::Commit() {
  Close();
  FsyncPath(temp_path_, O_RDONLY);
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) ThrowIo("rename failed", path_);
  committed_ = true;
  std::string directory = std::filesystem::path(path_).parent_path().string();
  if (directory.empty()) directory = ".";
  FsyncPath(directory, O_RDONLY | O_DIRECTORY);
}

void WriteFileAtomically(const std::string& path, const std::string& content, bool gzip) {
  AtomicFile file(path, gzip);
  file.Write(content);
  file.Commit();
}

std::string ReadFile(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw ParseError(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream content;
  content << stream.rdbuf();
  return content.str();
}

}  // namespace nbv

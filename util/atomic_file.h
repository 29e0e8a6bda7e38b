// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace nbv {

// Writes a file so that readers see either nothing or the complete content: data goes to a
// temporary sibling ("<path>.tmp.<pid>"), and Commit() fsyncs it, renames it over <path> and
// fsyncs the directory. If the object is destroyed without Commit() (an exception, a failed
// run), the temporary is removed, so no half-written output is ever left behind.
class AtomicFile {
 public:
  // Opens the temporary for writing; throws SystemError naming the path on failure, and
  // ConfigError when <path> exists and is not a regular file (/dev/null, a directory, a pipe).
  // With gzip = true the content is gzip-compressed (zlib, no timestamp in the header, so the
  // bytes are deterministic).
  explicit AtomicFile(const std::string& path, bool gzip = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(const void* data, size_t size);
  void Write(const std::string& text) { Write(text.data(), text.size()); }

  // Makes the file durable and visible under its final name. Throws on any I/O error.
  void Commit();

  const std::string& path() const { return path_; }

 private:
  void Close();

  std::string path_;
  std::string temp_path_;
  bool gzip_;
  void* handle_ = nullptr;  // FILE* or gzFile
  bool committed_ = false;
};

// Convenience: atomically replaces <path> with <content>.
void WriteFileAtomically(const std::string& path, const std::string& content, bool gzip = false);

// Reads a whole (plain) file; throws ParseError naming the file if it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace nbv

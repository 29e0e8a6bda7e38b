// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>

namespace nbv {

// Reads a text file line by line, transparently decompressing gzip (zlib reads plain files
// as they are, so "points.csv" and "points.csv.gz" go through the same path).
// A truncated or corrupt gzip stream throws ParseError naming the file and the line reached,
// instead of silently ending early. Not thread-safe; one reader per file.
class LineReader {
 public:
  // Throws ParseError if the file cannot be opened.
  explicit LineReader(const std::string& path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // Reads the next line into *line without its '\n' or '\r\n'. Returns false at the end.
  bool Next(std::string* line);

  // 1-based number of the line last returned by Next() (0 before the first).
  int64_t line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  void* file_ = nullptr;  // gzFile; kept opaque so zlib.h stays out of this header.
  int64_t line_number_ = 0;
};

}  // namespace nbv

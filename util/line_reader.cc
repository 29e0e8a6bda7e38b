// SPDX-License-Identifier: Apache-2.0
#include "util/line_reader.h"

#include <zlib.h>

#include <cerrno>
#include <cstring>

#include "util/errors.h"

namespace nbv {

LineReader::LineReader(const std::string& path) : path_(path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw ParseError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  gzbuffer(file, 1 << 18);
  file_ = file;
}

LineReader::~LineReader() {
  if (file_ != nullptr) gzclose(static_cast<gzFile>(file_));
}

bool LineReader::Next(std::string* line) {
  gzFile file = static_cast<gzFile>(file_);
  line->clear();
  char buffer[4096];
  bool complete = false;
  while (gzgets(file, buffer, sizeof(buffer)) != nullptr) {
    const size_t length = std::strlen(buffer);
    line->append(buffer, length);
    if (length > 0 && buffer[length - 1] == '\n') {
      complete = true;
      break;
    }
  }
  // zlib reports a truncated stream as soon as it reads the end of the input, while complete
  // lines may still be buffered: those are returned, and the error surfaces at the line it cuts.
  if (!complete) {
    int error = Z_OK;
    const char* message = gzerror(file, &error);
    if (error != Z_OK && error != Z_STREAM_END) {
      throw ParseError(path_,
                       line_number_ + 1,
                       "",
                       std::string("corrupt or truncated compressed stream: ") + message);
    }
    if (line->empty()) return false;
  }
  ++line_number_;
  while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
  return true;
}

}  // namespace nbv

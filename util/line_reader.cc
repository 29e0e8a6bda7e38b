// SPDX-License-Identifier: Apache-2.0
#include "util/line_reader.h"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "util/errors.h"

namespace nbv {

LineReader::LineReader(const std::string& path) : path_(path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw ParseError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  // A 256 KiB buffer reads large files in few system calls; a small file gets one of its own size,
  // as allocating and clearing 256 KiB would cost more than reading it.
  struct stat info {};
  const off_t size = stat(path.c_str(), &info) == 0 ? info.st_size : 0;
  gzbuffer(file, static_cast<unsigned>(std::clamp<off_t>(size, 8 << 10, 1 << 18)));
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

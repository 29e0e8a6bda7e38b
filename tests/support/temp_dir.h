// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace nbv::testing {

// A fresh directory under $TMPDIR (or /tmp), removed with its content on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // path() + "/" + name
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Writes text to a file (plain, or gzip when the name ends in ".gz"). For test fixtures.
void WriteText(const std::string& path, const std::string& text);

// Runs a shell command, capturing stdout (and stderr when merge_stderr). Returns the exit code.
int RunCommand(const std::string& command, std::string* output, bool merge_stderr = true);

// Directory holding the project's executables (NBV_BIN_DIR, set by CTest), for CLI tests.
std::string BinDir();

}  // namespace nbv::testing

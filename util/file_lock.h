// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace nbv {

// An exclusive advisory lock (flock) on the file `path`, held while the object lives and released
// by the kernel if the process dies. The file records the holder's pid; it is left in place
// (removing it would let a waiting opener lock a file that no longer has a name). Throws
// ConfigError naming `what`, the lock file and the holder's pid when another process holds the
// lock, SystemError when the file cannot be opened.
class FileLock {
 public:
  FileLock(const std::string& path, const std::string& what);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace nbv

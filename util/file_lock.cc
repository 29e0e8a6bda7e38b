// SPDX-License-Identifier: Apache-2.0
#include "util/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "util/errors.h"

namespace nbv {

FileLock::FileLock(const std::string& path, const std::string& what) {
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw SystemError(path + ": cannot open lock file: " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = "";
    const ssize_t n = pread(fd_, holder, sizeof(holder) - 1, 0);
    holder[n > 0 ? n : 0] = '\0';
    close(fd_);
    fd_ = -1;
    throw ConfigError(what + " is in use by another process (pid " +
                      std::string(*holder ? holder : "unknown") + ", lock " + path + ")");
  }
  const std::string pid = std::to_string(getpid());
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock is held all the same; only the holder's pid is missing for others' messages.
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) close(fd_);  // releases the flock
}

}  // namespace nbv

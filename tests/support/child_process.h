// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace nbv::testing {

// A child process whose stdout the test reads line by line, and which it may kill at any moment.
class ChildProcess {
 public:
  // Starts argv[0] with the arguments (no shell). Throws std::runtime_error on failure.
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();  // kills and reaps the child if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Next line of stdout without the newline; false at end of output.
  bool ReadLine(std::string* line);
  void Kill(int signal);
  // Waits for the child; returns its exit code, or -signal if a signal ended it.
  int Wait();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  bool reaped_ = false;
  int status_ = 0;
};

}  // namespace nbv::testing

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <fstream>
#include <string>

namespace nbv::bench {

// A memory figure of a Linux process's status file (e.g. "/proc/self/status", field "VmHWM"), in
// MB; 0 when the file or the field is gone (the process has exited).
inline double ProcStatusMb(const std::string& status_path, const std::string& field) {
  std::ifstream status(status_path);
  const std::string prefix = field + ":";
  for (std::string line; std::getline(status, line);) {
    if (line.rfind(prefix, 0) == 0) return std::stod(line.substr(prefix.size())) / 1024.0;
  }
  return 0;
}

}  // namespace nbv::bench

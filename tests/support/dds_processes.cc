// SPDX-License-Identifier: Apache-2.0
#include "tests/support/dds_processes.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <thread>

#include "tests/support/temp_dir.h"
#include "util/random.h"

namespace nbv::testing {

void IsolateDds(const std::string& test_name) {
  const std::string config = std::string(NBV_SOURCE_DIR) + "/bringup/cyclonedds_loopback.xml";
  setenv("CYCLONEDDS_URI", ("file://" + config).c_str(), 1);
  const int domain = 1 + static_cast<int>(HashString(test_name) % 100);
  setenv("NBV_DDS_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv("NBV_DDS_TAG", (test_name + "_" + std::to_string(getpid())).c_str(), 1);
}

std::unique_ptr<ChildProcess> StartComponent(const std::string& component,
                                             const std::vector<std::string>& sets) {
  std::vector<std::string> argv = {BinDir() + "/" + component};
  for (const std::string& set : sets) {
    argv.push_back("--set");
    argv.push_back(set);
  }
  return std::make_unique<ChildProcess>(argv);
}

int WaitOrKill(ChildProcess* process, std::chrono::seconds deadline) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < end) {
    if (kill(process->pid(), 0) != 0) break;
    int status = 0;
    if (waitpid(process->pid(), &status, WNOHANG) == process->pid()) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  process->Kill(SIGKILL);
  return process->Wait() == -SIGKILL ? -999 : process->Wait();
}

}  // namespace nbv::testing

// SPDX-License-Identifier: Apache-2.0
// nbv_launch with real child processes: prefixes, required processes, restarts, exit codes, errors.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

#include "components/launch/launch_description.h"
#include "tests/support/child_process.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv {
namespace {

using testing::RunCommand;
using testing::TempDir;

int Launch(const std::string& file, std::string* output) {
  return RunCommand(testing::BinDir() + "/nbv_launch " + file, output);
}

TEST_CASE("nbv_launch: output is prefixed, the launch ends with its required processes",
          "[launch]") {
  TempDir dir;
  testing::WriteText(
      dir.File("ok.yaml"),
      "environment: {GREETING: hello}\n"
      "processes:\n"
      "  - {name: talker, command: [bash, -c, 'echo $GREETING; exit 0'], required: true}\n"
      "  - {name: sleeper, command: [sleep, '30']}\n");
  std::string output;
  const auto start = std::chrono::steady_clock::now();
  CHECK(Launch(dir.File("ok.yaml"), &output) == 0);
  CHECK(std::chrono::steady_clock::now() - start <
        std::chrono::seconds(20));  // sleeper was stopped
  CHECK(output.find("[talker] hello") != std::string::npos);
  CHECK(output.find("[launch] stopped sleeper") != std::string::npos);
}

// Starts nbv_launch on a one-process file whose child writes its pid; returns the child's pid.
pid_t StartSleeperLaunch(const TempDir& dir, std::unique_ptr<testing::ChildProcess>* launcher) {
  testing::WriteText(dir.File("sleeper.yaml"),
                     "processes:\n  - {name: sleeper, command: [bash, -c, 'echo $$ > " +
                         dir.File("child.pid") + "; exec sleep 60'], required: true}\n");
  *launcher = std::make_unique<testing::ChildProcess>(
      std::vector<std::string>{testing::BinDir() + "/nbv_launch", dir.File("sleeper.yaml")});
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  std::string pid;
  while (pid.empty() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (std::filesystem::exists(dir.File("child.pid"))) pid = ReadFile(dir.File("child.pid"));
  }
  REQUIRE_FALSE(pid.empty());
  return static_cast<pid_t>(std::stol(pid));
}

bool ExitsWithin(pid_t pid, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (kill(pid, 0) != 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST_CASE("nbv_launch: children die with a killed launcher, SIGHUP stops the launch", "[launch]") {
  {
    TempDir dir;
    std::unique_ptr<testing::ChildProcess> launcher;
    const pid_t child = StartSleeperLaunch(dir, &launcher);
    launcher->Kill(SIGKILL);
    launcher->Wait();
    CHECK(ExitsWithin(child, std::chrono::seconds(10)));  // no orphan left behind
  }
  {
    TempDir dir;
    std::unique_ptr<testing::ChildProcess> launcher;
    const pid_t child = StartSleeperLaunch(dir, &launcher);
    launcher->Kill(SIGHUP);  // a closed terminal
    CHECK(launcher->Wait() == 130);
    CHECK(ExitsWithin(child, std::chrono::seconds(10)));
  }
}

TEST_CASE("nbv_launch: a failing process ends the launch with its exit code", "[launch]") {
  TempDir dir;
  testing::WriteText(dir.File("fail.yaml"),
                     "processes:\n"
                     "  - {name: worker, command: [bash, -c, 'exit 3']}\n"
                     "  - {name: main, command: [sleep, '30'], required: true}\n");
  std::string output;
  CHECK(Launch(dir.File("fail.yaml"), &output) == 3);
  CHECK(output.find("worker failed") != std::string::npos);
}

TEST_CASE("nbv_launch: restart on failure", "[launch]") {
  TempDir dir;
  const std::string marker = dir.File("marker");
  testing::WriteText(dir.File("restart.yaml"),
                     "processes:\n"
                     "  - name: flaky\n"
                     "    command: [bash, -c, 'if [ -f " +
                         marker + " ]; then echo second; exit 0; fi; touch " + marker +
                         "; exit 1']\n"
                         "    restart: on-failure\n"
                         "    required: true\n");
  std::string output;
  CHECK(Launch(dir.File("restart.yaml"), &output) == 0);
  CHECK(output.find("restarting flaky (1/5)") != std::string::npos);
  CHECK(output.find("[flaky] second") != std::string::npos);
}

TEST_CASE("nbv_launch: bad descriptions name the file, line and field", "[launch]") {
  TempDir dir;
  testing::WriteText(dir.File("bad.yaml"),
                     "processes:\n  - {name: x, command: [true], restart: sometimes}\n");
  std::string output;
  CHECK(Launch(dir.File("bad.yaml"), &output) == 1);
  CHECK(output.find("bad.yaml:2") != std::string::npos);
  CHECK(output.find("restart") != std::string::npos);
  testing::WriteText(dir.File("env.yaml"),
                     "processes:\n  - {name: x, command: ['${NBV_SURELY_UNSET_VARIABLE}']}\n");
  CHECK(Launch(dir.File("env.yaml"), &output) == 1);
  CHECK(output.find("NBV_SURELY_UNSET_VARIABLE") != std::string::npos);
  CHECK(Launch(dir.File("missing.yaml"), &output) == 1);
}

TEST_CASE("Launch description: a container entry becomes one nbv_container command", "[launch]") {
  TempDir dir;
  setenv("NBV_TEST_STORE", "/tmp/s", 1);
  testing::WriteText(dir.File("c.yaml"),
                     "processes:\n"
                     "  - name: pipeline\n"
                     "    required: true\n"
                     "    container:\n"
                     "      - {node: store_writer, required: true, args: [--set, "
                     "'store_dir=${NBV_TEST_STORE}']}\n"
                     "      - {node: mesh_oracle}\n");
  const launch::LaunchDescription description = launch::LoadLaunchDescription(dir.File("c.yaml"));
  REQUIRE(description.processes.size() == 1);
  CHECK(description.processes[0].required);
  CHECK(description.processes[0].command == std::vector<std::string>{"nbv_container",
                                                                     "--until",
                                                                     "store_writer",
                                                                     "--node",
                                                                     "store_writer",
                                                                     "--set",
                                                                     "store_dir=/tmp/s",
                                                                     "--node",
                                                                     "mesh_oracle"});
  testing::WriteText(dir.File("both.yaml"),
                     "processes:\n  - name: x\n    command: [true]\n    container: [{node: a}]\n");
  CHECK_THROWS_WITH(launch::LoadLaunchDescription(dir.File("both.yaml")),
                    Catch::Contains("both.yaml:2") && Catch::Contains("exactly one of"));
}

}  // namespace
}  // namespace nbv

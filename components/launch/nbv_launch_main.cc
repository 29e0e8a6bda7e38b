// SPDX-License-Identifier: Apache-2.0
// nbv_launch: starts the processes of a launch description, prefixes their output with their name,
// restarts crashed ones when asked, stops everything in reverse order on Ctrl-C, when all required
// processes are done, or when a process fails without restart, and exits 0 only if every required
// process exited 0 (130 on Ctrl-C, SIGTERM or SIGHUP; a failed process's code otherwise). Children
// get SIGTERM when the launcher dies in any way (PR_SET_PDEATHSIG).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "components/launch/launch_description.h"
#include "util/errors.h"

namespace {

using nbv::launch::ProcessSpec;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_interrupted = 0;
void OnSignal(int) { g_interrupted = 1; }

struct Running {
  ProcessSpec spec;
  pid_t pid = -1;
  int out_fd = -1;
  std::string partial;
  int restarts = 0;
  bool exited = false;
  int exit_code = 0;
};

void Emit(Running* process, const char* data, size_t size) {
  process->partial.append(data, size);
  for (size_t newline; (newline = process->partial.find('\n')) != std::string::npos;) {
    std::fprintf(stdout,
                 "[%s] %s\n",
                 process->spec.name.c_str(),
                 process->partial.substr(0, newline).c_str());
    process->partial.erase(0, newline + 1);
  }
  std::fflush(stdout);
}

void Start(Running* process, const std::string& bin_dir) {
  int fds[2];
  if (pipe(fds) != 0) throw nbv::SystemError(std::string("pipe: ") + std::strerror(errno));
  std::string executable = process->spec.command[0];
  if (executable.find('/') == std::string::npos &&
      std::filesystem::exists(bin_dir + "/" + executable)) {
    executable = bin_dir + "/" + executable;
  }
  const pid_t launcher = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw nbv::SystemError(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);  // Ctrl-C reaches the launcher only; it stops children in order
    // ... and a launcher that dies any other way (SIGKILL, a closed terminal) takes its children
    // with it, so no orphan races a rerun.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != launcher) _exit(1);  // the launcher died before prctl took effect
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> argv;
    argv.push_back(executable.data());
    for (size_t i = 1; i < process->spec.command.size(); ++i)
      argv.push_back(process->spec.command[i].data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "cannot execute %s\n", executable.c_str());
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  process->pid = pid;
  process->out_fd = fds[0];
  process->exited = false;
  std::fprintf(stdout, "[launch] started %s (pid %d)\n", process->spec.name.c_str(), pid);
}

void Drain(Running* process) {
  if (process->out_fd < 0) return;
  char buffer[8192];
  ssize_t n;
  while ((n = read(process->out_fd, buffer, sizeof(buffer))) > 0)
    Emit(process, buffer, static_cast<size_t>(n));
  if (n == 0) {
    if (!process->partial.empty()) Emit(process, "\n", 1);
    close(process->out_fd);
    process->out_fd = -1;
  }
}

// Stops the processes still running, last started first: SIGTERM, then SIGKILL after 5 s.
void StopAll(std::vector<Running>* processes) {
  for (auto it = processes->rbegin(); it != processes->rend(); ++it) {
    if (it->exited || it->pid < 0) continue;
    kill(it->pid, SIGTERM);
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    int status = 0;
    while (waitpid(it->pid, &status, WNOHANG) == 0) {
      Drain(&*it);
      if (Clock::now() > deadline) {
        std::fprintf(stdout, "[launch] %s did not stop, killing it\n", it->spec.name.c_str());
        kill(it->pid, SIGKILL);
        waitpid(it->pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    Drain(&*it);
    it->exited = true;
    it->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::fprintf(stdout, "[launch] stopped %s\n", it->spec.name.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Start the processes of a launch description (YAML) and supervise them."};
  std::string file;
  app.add_option("FILE", file, "Launch description, e.g. bringup/label_pipeline.launch.yaml")
      ->required();
  CLI11_PARSE(app, argc, argv);
  std::vector<Running> processes;
  try {
    const nbv::launch::LaunchDescription description = nbv::launch::LoadLaunchDescription(file);
    for (const auto& [name, value] : description.environment)
      setenv(name.c_str(), value.c_str(), 1);
    const std::string bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    std::signal(SIGHUP, OnSignal);  // a closed terminal stops the launch like Ctrl-C
    for (const ProcessSpec& spec : description.processes) {
      Running running;
      running.spec = spec;
      processes.push_back(running);
      Start(&processes.back(), bin_dir);
    }
    int result = 0;
    while (true) {
      std::vector<pollfd> fds;
      for (const Running& p : processes) {
        if (p.out_fd >= 0) fds.push_back({p.out_fd, POLLIN, 0});
      }
      poll(fds.data(), fds.size(), 100);
      for (Running& p : processes) Drain(&p);
      if (g_interrupted) {
        std::fprintf(stdout, "[launch] interrupted: stopping everything\n");
        StopAll(&processes);
        return 130;
      }
      for (Running& p : processes) {
        if (p.exited) continue;
        int status = 0;
        if (waitpid(p.pid, &status, WNOHANG) != p.pid) continue;
        Drain(&p);
        p.exited = true;
        p.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        std::fprintf(stdout, "[launch] %s exited with code %d\n", p.spec.name.c_str(), p.exit_code);
        if (p.exit_code != 0 && p.spec.restart_on_failure &&
            p.restarts < description.max_restarts) {
          ++p.restarts;
          std::fprintf(stdout,
                       "[launch] restarting %s (%d/%d)\n",
                       p.spec.name.c_str(),
                       p.restarts,
                       description.max_restarts);
          Start(&p, bin_dir);
        } else if (p.exit_code != 0 && result == 0) {
          // A failed process that is not restarted ends the launch: the job cannot complete.
          std::fprintf(stdout, "[launch] %s failed: stopping everything\n", p.spec.name.c_str());
          result = p.exit_code;
        }
      }
      bool required_running = false, any_required = false;
      for (const Running& p : processes) {
        any_required = any_required || p.spec.required;
        required_running = required_running || (p.spec.required && !p.exited);
      }
      if ((any_required && !required_running) || (result != 0)) break;
      if (!any_required && std::all_of(processes.begin(), processes.end(), [](const Running& p) {
            return p.exited;
          }))
        break;
    }
    StopAll(&processes);
    std::fprintf(stdout, "[launch] done (exit code %d)\n", result);
    return result;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nbv_launch: error: %s\n", error.what());
    StopAll(&processes);
    return 1;
  }
}

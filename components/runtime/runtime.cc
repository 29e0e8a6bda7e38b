// SPDX-License-Identifier: Apache-2.0
#include "components/runtime/runtime.h"

#include <malloc.h>
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "util/csv_reader.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

std::atomic<bool> g_stop{false};
// The stop guards of the live runtimes, triggered by RequestStop.
std::mutex g_guards_mutex;
std::set<const dds::GuardCondition*> g_guards;

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void RequestStop() {
  g_stop.store(true);
  const std::lock_guard<std::mutex> lock(g_guards_mutex);
  for (const dds::GuardCondition* guard : g_guards) guard->Trigger();
}

void InstallShutdownHandlers() {
  sigset_t signals;
  sigemptyset(&signals);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, signal);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    int received = 0;
    while (sigwait(&signals, &received) == 0) RequestStop();
  }).detach();
}

int DefaultDomainId() {
  const char* text = std::getenv("NBV_DDS_DOMAIN");
  if (text == nullptr || *text == '\0') return 0;
  const std::optional<int64_t> domain = ParseInt64(text);
  if (!domain || *domain < 0 || *domain > 232) {
    throw ConfigError(std::string("$NBV_DDS_DOMAIN = '") + text +
                      "'; violated: an integer in [0, 232] (a DDS domain id)");
  }
  return static_cast<int>(*domain);
}

void RegisterParameters(RuntimeOptions* options, ParameterSet* parameters) {
  options->domain_id = DefaultDomainId();
  parameters->Add(
      "dds.domain_id", &options->domain_id, "DDS domain id, 0-232 (default: $NBV_DDS_DOMAIN or 0)");
  parameters->Add(
      "status_period_s", &options->status_period_s, "heartbeat period on rt/nbv/status, s");
  parameters->Add("node_name",
                  &options->node_name,
                  "name of this instance in logs, heartbeats and headers (default: the component)");
  parameters->Add("expected_datasets",
                  &options->expected_datasets,
                  "dataset sources on nbv/dataset to wait for before exiting or finalising (2: a "
                  "recording closed loop)");
}

Runtime::Runtime(const std::string& name, const RuntimeOptions& options)
    : name_(options.node_name.empty() ? name : options.node_name),
      options_(options),
      participant_(options.domain_id),
      status_topic_(participant_,
                    &nbv_msgs_msg_dds__ComponentStatus__desc,
                    dds::kStatusTopic,
                    dds::StatusQos()),
      status_writer_(participant_, status_topic_, dds::StatusQos()),
      stop_guard_(participant_) {
  const std::lock_guard<std::mutex> lock(g_guards_mutex);
  g_guards.insert(&stop_guard_);
  if (g_stop.load()) stop_guard_.Trigger();
}

Runtime::~Runtime() {
  const std::lock_guard<std::mutex> lock(g_guards_mutex);
  g_guards.erase(&stop_guard_);
}

bool Runtime::ShouldStop() const { return g_stop.load(); }

dds::WaitSet Runtime::MakeWaitSet() const {
  dds::WaitSet waitset(participant_);
  waitset.Attach(stop_guard_);
  return waitset;
}

void Runtime::Log(const std::string& level, const std::string& message) const {
  std::fprintf(stderr,
               "ts=%.3f component=%s level=%s msg=%s\n",
               NowNs() * 1e-9,
               name_.c_str(),
               level.c_str(),
               message.c_str());
}

void Runtime::Heartbeat(const std::string& state,
                        uint64_t processed,
                        uint64_t errors,
                        const std::string& last_error,
                        bool force) {
  const int64_t now = NowNs();
  if (!force && now - last_heartbeat_ns_ < static_cast<int64_t>(options_.status_period_s * 1e9))
    return;
  last_heartbeat_ns_ = now;
  Outgoing<nbv_msgs_msg_dds__ComponentStatus_> out;
  out.msg.name = out.storage.String(name_);
  FillHeader(&out.msg.header, &out.storage, name_, ++status_seq_);
  out.msg.state = out.storage.String(state);
  out.msg.processed = processed;
  out.msg.errors = errors;
  out.msg.last_error = out.storage.String(last_error);
  status_writer_.Write(out.msg);
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

namespace {

// Parses one component's arguments into its parameters. Returns the exit code when the program
// is done already (--help, --print-params, a bad argument).
std::optional<int> ParseComponentArgs(const ComponentInfo& info,
                                      std::vector<std::string> args,
                                      ParameterSet* parameters) {
  CLI::App app{info.description, info.name};
  std::string params_file;
  std::vector<std::string> overrides;
  bool print = false;
  app.add_option("--params",
                 params_file,
                 "ROS 2 style parameter file (sections '/**' and '" + info.name + "')");
  app.add_option("--set", overrides, "Override a parameter: key=value (repeatable)");
  app.add_flag("--print-params", print, "Print every parameter with its value and exit");
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector last argument first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }
  if (!params_file.empty()) parameters->LoadRosYaml(params_file, info.name);
  for (const std::string& assignment : overrides) parameters->Set(assignment);
  if (print) {
    std::cout << parameters->ToYaml();
    return 0;
  }
  return std::nullopt;
}

// A component ready to run: its options bound to parameters that have been read.
struct ConfiguredComponent {
  const ComponentInfo* info = nullptr;
  std::unique_ptr<Component> component;
  RuntimeOptions runtime_options;
  std::unique_ptr<ParameterSet> parameters;
};

std::optional<int> Configure(const ComponentInfo& info,
                             const std::vector<std::string>& args,
                             ConfiguredComponent* out) {
  out->info = &info;
  out->component = info.make();
  out->parameters = std::make_unique<ParameterSet>();
  RegisterParameters(&out->runtime_options, out->parameters.get());
  out->component->RegisterParameters(out->parameters.get());
  return ParseComponentArgs(info, args, out->parameters.get());
}

int Run(ConfiguredComponent* configured) {
  const std::string& name = configured->info->name;
  try {
    Runtime runtime(name, configured->runtime_options);
    runtime.Log("info",
                "starting on DDS domain " + std::to_string(configured->runtime_options.domain_id));
    return configured->component->Run(&runtime);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "component=%s level=error msg=%s\n", name.c_str(), error.what());
    return 1;
  }
}

}  // namespace

int RunComponentMain(int argc, char** argv, const ComponentInfo& component) {
  ConfiguredComponent configured;
  try {
    if (const auto done =
            Configure(component, std::vector<std::string>(argv + 1, argv + argc), &configured)) {
      return *done;
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "component=%s level=error msg=%s\n", component.name.c_str(), error.what());
    return 1;
  }
  InstallShutdownHandlers();
  return Run(&configured);
}

int RunContainerMain(int argc, char** argv, const std::vector<ComponentInfo>& available) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string usage =
      "usage: nbv_container [--until NAME]... --node NAME [ARGS...] ...; NAME one of:";
  for (const ComponentInfo& info : available) usage += " " + info.name;
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::printf(
        "%s\nRuns several components in one process, each on its own thread with its own "
        "participant; ARGS are the component's own (--params FILE, --set key=value).\n",
        usage.c_str());
    return args.empty() ? 1 : 0;
  }
  std::vector<std::string> until;
  // A deque: the parameters point into each node's options, which must never move.
  std::deque<ConfiguredComponent> nodes;
  try {
    size_t i = 0;
    for (; i < args.size() && args[i] != "--node"; ++i) {
      if (args[i] != "--until" || i + 1 == args.size()) {
        throw ConfigError("unexpected argument '" + args[i] + "'; " + usage);
      }
      until.push_back(args[++i]);
    }
    while (i < args.size()) {
      if (i + 1 == args.size()) throw ConfigError("--node needs a component name; " + usage);
      const std::string& name = args[i + 1];
      size_t end = i + 2;
      while (end < args.size() && args[end] != "--node") ++end;
      const auto info = std::find_if(
          available.begin(), available.end(), [&](const auto& c) { return c.name == name; });
      if (info == available.end()) throw ConfigError("unknown component '" + name + "'; " + usage);
      nodes.emplace_back();
      if (const auto done =
              Configure(*info, {args.begin() + i + 2, args.begin() + end}, &nodes.back())) {
        return *done;
      }
      i = end;
    }
    if (nodes.empty()) throw ConfigError("no --node given; " + usage);
    for (const std::string& name : until) {
      if (std::none_of(
              nodes.begin(), nodes.end(), [&](const auto& n) { return n.info->name == name; })) {
        throw ConfigError("--until " + name + ": no such --node");
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nbv_container: error: %s\n", error.what());
    return 1;
  }
  InstallShutdownHandlers();
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::optional<int>> results(nodes.size());
  std::vector<std::thread> threads;
  for (size_t n = 0; n < nodes.size(); ++n) {
    threads.emplace_back([&, n] {
      const int code = Run(&nodes[n]);
      const std::lock_guard<std::mutex> lock(mutex);
      results[n] = code;
      changed.notify_all();
    });
  }
  int exit_code = 0;
  {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] {
      bool waiting = false;
      for (size_t n = 0; n < nodes.size(); ++n) {
        if (results[n] && *results[n] != 0) return true;  // a failed node ends the container
        const bool awaited =
            until.empty() ||
            std::find(until.begin(), until.end(), nodes[n].info->name) != until.end();
        waiting = waiting || (awaited && !results[n]);
      }
      return !waiting;
    });
    for (const auto& result : results) {
      if (result && *result != 0) exit_code = 1;
    }
  }
  RequestStop();
  for (std::thread& thread : threads) thread.join();
  return exit_code;
}

}  // namespace nbv::components

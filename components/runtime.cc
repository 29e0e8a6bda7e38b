// SPDX-License-Identifier: Apache-2.0
#include "components/runtime.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "components/conversions.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop.store(true); }

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

void InstallShutdownHandlers() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

void RegisterParameters(RuntimeOptions* options, ParameterSet* parameters) {
  if (const char* domain = std::getenv("NBV_DDS_DOMAIN")) options->domain_id = std::atoi(domain);
  parameters->Add("dds.domain_id", &options->domain_id, "DDS domain id, 0-101 (default: $NBV_DDS_DOMAIN or 0)");
  parameters->Add("status_period_s", &options->status_period_s, "heartbeat period on rt/nbv/status, s");
}

Runtime::Runtime(const std::string& name, const RuntimeOptions& options)
    : name_(name),
      options_(options),
      participant_(options.domain_id),
      status_topic_(participant_, &nbv_msg_ComponentStatus_desc, dds::kStatusTopic, dds::StatusQos()),
      status_writer_(participant_, status_topic_, dds::StatusQos()) {}

Runtime::~Runtime() = default;

bool Runtime::ShouldStop() const { return g_stop.load(); }

void Runtime::Log(const std::string& level, const std::string& message) const {
  std::fprintf(stderr, "ts=%.3f component=%s level=%s msg=%s\n", NowNs() * 1e-9, name_.c_str(), level.c_str(),
               message.c_str());
}

void Runtime::Heartbeat(const std::string& state, uint64_t processed, uint64_t errors, const std::string& last_error,
                        bool force) {
  const int64_t now = NowNs();
  if (!force && now - last_heartbeat_ns_ < static_cast<int64_t>(options_.status_period_s * 1e9)) return;
  last_heartbeat_ns_ = now;
  Outgoing<nbv_msg_ComponentStatus> out;
  out.msg.name = out.storage.String(name_);
  FillHeader(&out.msg.header, &out.storage, name_, ++status_seq_);
  out.msg.state = out.storage.String(state);
  out.msg.processed = processed;
  out.msg.errors = errors;
  out.msg.last_error = out.storage.String(last_error);
  status_writer_.Write(out.msg);
}

int RunComponentMain(int argc, char** argv, const std::string& name, const std::string& description,
                     const std::function<void(ParameterSet*)>& register_parameters,
                     const std::function<int(Runtime*)>& run) {
  ParameterSet parameters;
  RuntimeOptions runtime_options;
  RegisterParameters(&runtime_options, &parameters);
  register_parameters(&parameters);
  CLI::App app{description};
  std::string params_file;
  std::vector<std::string> overrides;
  bool print = false;
  app.add_option("--params", params_file, "ROS 2 style parameter file (sections '/**' and '" + name + "')");
  app.add_option("--set", overrides, "Override a parameter: key=value (repeatable)");
  app.add_flag("--print-params", print, "Print every parameter with its value and exit");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!params_file.empty()) parameters.LoadRosYaml(params_file, name);
    for (const std::string& assignment : overrides) parameters.Set(assignment);
    if (print) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    InstallShutdownHandlers();
    Runtime runtime(name, runtime_options);
    runtime.Log("info", "starting on DDS domain " + std::to_string(runtime_options.domain_id));
    return run(&runtime);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "component=%s level=error msg=%s\n", name.c_str(), error.what());
    return 1;
  }
}

}  // namespace nbv::components

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "components/dds/dds.h"
#include "components/dds/qos_profiles.h"
#include "nbv.h"
#include "util/parameters.h"

namespace nbv::components {

// What every component shares: parameters (ROS 2 style YAML `--params FILE`, `--set key=value`),
// DDS participant on dds.domain_id, structured logs with the component name, a status heartbeat,
// and shutdown on SIGINT / SIGTERM (a flag the run loops poll; never exit() from a handler).
struct RuntimeOptions {
  int domain_id = 0;            // DDS domain; default from $NBV_DDS_DOMAIN when set
  double status_period_s = 1.0; // heartbeat period on rt/nbv/status
};

class Runtime {
 public:
  Runtime(const std::string& name, const RuntimeOptions& options);
  ~Runtime();

  const std::string& name() const { return name_; }
  const dds::Participant& participant() const { return participant_; }
  // True once SIGINT or SIGTERM arrived.
  bool ShouldStop() const;
  // "ts=<unix s> component=<name> level=<level> msg=<text>" on stderr.
  void Log(const std::string& level, const std::string& message) const;
  // Publishes the heartbeat when its period has passed (call from the run loop) or when forced.
  void Heartbeat(const std::string& state, uint64_t processed, uint64_t errors, const std::string& last_error,
                 bool force = false);
  uint64_t NextSeq() { return ++seq_; }

 private:
  std::string name_;
  RuntimeOptions options_;
  dds::Participant participant_;
  dds::Topic status_topic_;
  dds::Writer<nbv_msg_ComponentStatus> status_writer_;
  int64_t last_heartbeat_ns_ = 0;
  uint64_t seq_ = 0;
  uint64_t status_seq_ = 0;
};

// Registers dds.domain_id and status_period_s.
void RegisterParameters(RuntimeOptions* options, ParameterSet* parameters);

// The shared main of a component: parses --help / --params FILE / --set key=value (every
// registered parameter is listed by --print-params), then runs `run`. Errors are printed with the
// component name and give exit code 1; a clean shutdown gives 0.
int RunComponentMain(int argc, char** argv, const std::string& name, const std::string& description,
                     const std::function<void(ParameterSet*)>& register_parameters,
                     const std::function<int(Runtime*)>& run);

// Installs the SIGINT / SIGTERM handlers (RunComponentMain does this).
void InstallShutdownHandlers();

}  // namespace nbv::components

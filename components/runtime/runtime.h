// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "components/dds/dds.h"
#include "components/dds/qos_profiles.h"
#include "components/runtime/message_storage.h"
#include "nbv.h"
#include "util/parameters.h"

namespace nbv::components {

// What every component shares: parameters (ROS 2 style YAML `--params FILE`, `--set key=value`),
// DDS participant on dds.domain_id, structured logs with the node name, a status heartbeat, and
// shutdown on SIGINT / SIGTERM / SIGHUP: a signal thread sets the stop flag and triggers a guard
// condition that every waitset made by MakeWaitSet() has attached, so waiting loops wake at once.
struct RuntimeOptions {
  int domain_id = 0;             // DDS domain; default from $NBV_DDS_DOMAIN when set
  double status_period_s = 1.0;  // heartbeat period on rt/nbv/status
  std::string node_name;         // names this instance (headers, heartbeat); default: component
  // Sources on nbv/dataset a worker waits for before it exits or a store finalises: 1 (the
  // replay), 2 for a closed loop that records its episodes (the replay and view_executor), so
  // that an announcement late in discovery cannot be missed.
  int expected_datasets = 1;
};

class Runtime {
 public:
  Runtime(const std::string& name, const RuntimeOptions& options);
  ~Runtime();

  // The node's name: in log lines, heartbeats and the `source` of every header it publishes.
  const std::string& name() const { return name_; }
  // Renames the node (before creating publishers), e.g. mesh_oracle after its shard.
  void SetName(const std::string& name) { name_ = name; }
  // True when node_name was set by a parameter (then SetName should not override it).
  bool HasConfiguredName() const { return !options_.node_name.empty(); }
  int expected_datasets() const { return options_.expected_datasets; }
  const dds::Participant& participant() const { return participant_; }
  // True once SIGINT, SIGTERM or SIGHUP arrived (or RequestStop was called).
  bool ShouldStop() const;
  // A waitset on this participant that also wakes when the component is asked to stop.
  dds::WaitSet MakeWaitSet() const;
  // "ts=<unix s> component=<name> level=<level> msg=<text>" on stderr.
  void Log(const std::string& level, const std::string& message) const;
  // Publishes the heartbeat when its period has passed (call from the run loop) or when forced.
  // With each heartbeat the process returns the heap's free pages to the system (glibc's
  // malloc_trim): a component that falls behind holds many large samples at once, and glibc keeps
  // the freed space of that peak, scattered between live allocations, so RSS would climb with every
  // backlog (vin_scorer under load: 200 MB to 1.7 GB in four minutes; flat with the trim).
  void Heartbeat(const std::string& state,
                 uint64_t processed,
                 uint64_t errors,
                 const std::string& last_error,
                 bool force = false);

 private:
  std::string name_;
  RuntimeOptions options_;
  dds::Participant participant_;
  dds::Topic status_topic_;
  dds::Writer<nbv_msgs_msg_dds__ComponentStatus_> status_writer_;
  dds::GuardCondition stop_guard_;
  int64_t last_heartbeat_ns_ = 0;
  uint64_t status_seq_ = 0;
};

// A writer of one topic that stamps every sample's header: `source` is the node's name and `seq`
// counts this writer's samples from 1, as the IDL's Header says. Publishing retries on
// back-pressure (never dropping a sample) until the component is asked to stop, then gives up.
template <typename Message>
class Publisher {
 public:
  Publisher(Runtime* runtime, const dds::Topic& topic, const dds::Qos& qos)
      : runtime_(runtime), writer_(runtime->participant(), topic, qos) {}
  // Returns false when the component stopped before the sample could be written.
  bool Publish(Outgoing<Message>* out) {
    FillHeader(&out->msg.header, &out->storage, runtime_->name(), ++seq_);
    return writer_.Write(out->msg, [this] {
      if (!warned_) runtime_->Log("warning", "writer blocked (back-pressure), retrying");
      warned_ = true;
      return !runtime_->ShouldStop();
    });
  }
  dds::Writer<Message>& writer() { return writer_; }
  uint64_t published() const { return seq_; }

 private:
  Runtime* runtime_;
  dds::Writer<Message> writer_;
  uint64_t seq_ = 0;
  bool warned_ = false;
};

// The DDS domain of every program of the project unless told otherwise: $NBV_DDS_DOMAIN, else 0.
// Throws ConfigError for a value that is not a domain id.
int DefaultDomainId();

// Asks every component loop to stop (what the signal thread does).
void RequestStop();

// Registers dds.domain_id, status_period_s and node_name.
void RegisterParameters(RuntimeOptions* options, ParameterSet* parameters);

// A component as its executable and the container see it (in the manner of rclcpp_components):
// it owns its options, registers them as parameters, and then runs its node with them.
class Component {
 public:
  virtual ~Component() = default;
  virtual void RegisterParameters(ParameterSet* parameters) = 0;
  // Builds the node from the parameters and runs it until it is done or asked to stop; returns the
  // exit code (0: done or stopped cleanly).
  virtual int Run(Runtime* runtime) = 0;
};

struct ComponentInfo {
  std::string name;  // executable and default node name, e.g. "mesh_oracle"
  std::string description;
  std::function<std::unique_ptr<Component>()> make;
};

// The shared main of a component: parses --help / --params FILE / --set key=value (every
// registered parameter is listed by --print-params), then runs the component. Errors are printed
// with the component name and give exit code 1; a clean shutdown gives 0.
int RunComponentMain(int argc, char** argv, const ComponentInfo& component);

// The main of nbv_container: several components in one process, each on a thread of its own with
// its own participant and parameters:
//   nbv_container [--until NAME]... --node NAME [ARGS...] [--node NAME [ARGS...]]...
// where ARGS are that component's own arguments (--params, --set). The container ends when every
// --until node has returned (default: every node), stopping the others; a node that fails stops
// them all and gives the exit code 1.
int RunContainerMain(int argc, char** argv, const std::vector<ComponentInfo>& available);

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread and every thread it starts later (so
// DDS's threads never take them) and waits for them on a thread of its own, which calls
// RequestStop. Call before any other thread starts; RunComponentMain does this.
void InstallShutdownHandlers();

}  // namespace nbv::components

// SPDX-License-Identifier: Apache-2.0
// The labeling pipeline across hosts: three network namespaces joined by a bridge
// (bringup/netns_hosts.sh) stand for three machines. Host 1 runs sensor_replay,
// candidate_generator and store_writer, hosts 2 and 3 a mesh_oracle worker each, all with the
// network Cyclone configuration (bringup/cyclonedds_network.xml, multicast discovery on eth0).
// The store must equal `nbv_label --store` in a clean run, when the link of one worker host goes
// down for 30 s and comes back, and when one worker host is lost for good. Needs root
// (CAP_NET_ADMIN): without it every case exits 77, which CTest reports as skipped; with it a
// failed set-up fails the case.
#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/child_process.h"
#include "tests/support/dds_processes.h"
#include "tests/support/pipeline_fixture.h"
#include "tests/support/temp_dir.h"

namespace nbv {
namespace {

using testing::ChildProcess;
using testing::WaitOrKill;
using Clock = std::chrono::steady_clock;

const std::string kScript = std::string(NBV_SOURCE_DIR) + "/bringup/netns_hosts.sh";

// True when this process may create network namespaces and links (CAP_NET_ADMIN, bit 12 of the
// effective capabilities in /proc/self/status).
bool HasNetAdmin() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("CapEff:", 0) == 0) {
      const unsigned long long effective = std::stoull(line.substr(7), nullptr, 16);
      return (effective >> 12) & 1ull;
    }
  }
  return false;
}

// Simulated hosts for one test case; removed when it ends, however it ends.
class Hosts {
 public:
  Hosts(const std::string& test_name, int count)
      : prefix_("nbv" + std::to_string(getpid() % 100000) + test_name.substr(0, 1)), count_(count) {
    if (!HasNetAdmin()) {
      std::cerr << "network namespaces need CAP_NET_ADMIN, which this process lacks: skipped\n";
      std::exit(77);
    }
    // With the capability a failed set-up is a failure of the test, not a skip.
    std::string output;
    if (testing::RunCommand(Script("up", std::to_string(count)), &output) != 0) {
      std::string cleanup;
      testing::RunCommand(Script("down", std::to_string(count)), &cleanup);
      FAIL("bringup/netns_hosts.sh up failed:\n" + output);
    }
    testing::IsolateDds("multi_host_" + test_name);
  }
  ~Hosts() {
    processes_.clear();  // killed and reaped before their namespaces go
    std::string output;
    testing::RunCommand(Script("down", std::to_string(count_)), &output);
  }

  // Starts build/bin/<program> on host `host` (1-based) with the network configuration.
  ChildProcess* Start(int host, const std::string& program, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {
        "/usr/bin/env",  // finds ip on the PATH; every exec keeps the pid, so Kill reaches the
                         // program
        "ip",
        "netns",
        "exec",
        prefix_ + "h" + std::to_string(host),
        "env",
        "NBV_DDS_INTERFACE=eth0",
        "CYCLONEDDS_URI=file://" + std::string(NBV_SOURCE_DIR) + "/bringup/cyclonedds_network.xml",
        testing::BinDir() + "/" + program};
    argv.insert(argv.end(), args.begin(), args.end());
    processes_.push_back(std::make_unique<ChildProcess>(argv));
    return processes_.back().get();
  }
  ChildProcess* StartComponent(int host,
                               const std::string& component,
                               const std::vector<std::string>& sets = {}) {
    std::vector<std::string> args;
    for (const std::string& set : sets) {
      args.push_back("--set");
      args.push_back(set);
    }
    return Start(host, component, args);
  }
  void Link(int host, bool up) {
    std::string output;
    REQUIRE(testing::RunCommand(Script("link", std::to_string(host) + (up ? " up" : " down")),
                                &output) == 0);
  }

 private:
  // bringup/netns_hosts.sh ACTION PREFIX ARGS
  std::string Script(const std::string& action, const std::string& args) const {
    return "bash " + kScript + " " + action + " " + prefix_ + " " + args;
  }
  std::string prefix_;
  int count_;
  std::vector<std::unique_ptr<ChildProcess>> processes_;
};

// The renewals of worker leases seen on host 1 (nbv_topic echo nbv/workers), with when they came.
class LeaseWatcher {
 public:
  explicit LeaseWatcher(Hosts* hosts)
      : process_(hosts->Start(1, "nbv_topic", {"echo", "--json", "nbv/workers"})), thread_([this] {
          for (std::string line; process_->ReadLine(&line);) {
            if (line.find('{') == std::string::npos) continue;
            const auto sample = nlohmann::json::parse(line.substr(line.find('{')));
            std::lock_guard<std::mutex> lock(mutex_);
            seen_.push_back({sample.at("worker").get<std::string>(), Clock::now()});
          }
        }) {}
  ~LeaseWatcher() {
    process_->Kill(SIGINT);
    thread_.join();
  }
  // Workers whose renewals arrived between `from` and `to`, host name (the worker id's
  // "@<host>") aside: the id's pid tells the hosts' processes apart.
  std::vector<std::string> RenewedBetween(Clock::time_point from, Clock::time_point to) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> workers;
    for (const auto& [worker, when] : seen_) {
      if (when >= from && when <= to &&
          std::find(workers.begin(), workers.end(), worker) == workers.end())
        workers.push_back(worker);
    }
    return workers;
  }

 private:
  ChildProcess* process_;
  std::mutex mutex_;
  std::vector<std::pair<std::string, Clock::time_point>> seen_;
  std::thread thread_;
};

// Starts the pipeline: the data side on host 1, one worker on each of hosts 2 and 3.
struct Pipeline {
  ChildProcess* writer;
  ChildProcess* workers[2];
  ChildProcess* replay;
};
Pipeline StartPipeline(Hosts* hosts,
                       const std::string& store,
                       const std::vector<std::string>& replay_sets) {
  const auto& fixture = testing::PipelineScenes();
  Pipeline p{};
  p.writer = hosts->StartComponent(1, "store_writer", {"store_dir=" + store});
  p.workers[0] = hosts->StartComponent(2, "mesh_oracle");
  p.workers[1] = hosts->StartComponent(3, "mesh_oracle");
  hosts->StartComponent(1, "candidate_generator");
  std::vector<std::string> sets = {testing::SceneList(fixture.scenes)};
  sets.insert(sets.end(), replay_sets.begin(), replay_sets.end());
  p.replay = hosts->StartComponent(1, "sensor_replay", sets);
  return p;
}

TEST_CASE("Across hosts: three network namespaces build the store nbv_label builds",
          "[dds][multi_host]") {
  testing::PipelineScenes();
  Hosts hosts("clean", 3);
  testing::TempDir out;
  Pipeline p = StartPipeline(&hosts, out.File("store"), {"max_in_flight=8"});
  CHECK(WaitOrKill(p.writer, std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(p.replay, std::chrono::seconds(60)) == 0);
  for (ChildProcess* worker : p.workers) CHECK(WaitOrKill(worker, std::chrono::seconds(30)) == 0);
  testing::CheckSameAsReference(out.File("store"));
}

TEST_CASE("Across hosts: a worker host cut off for 30 s and plugged back in loses nothing",
          "[dds][multi_host]") {
  testing::PipelineScenes();
  Hosts hosts("partition", 3);
  testing::TempDir out;
  LeaseWatcher leases(&hosts);
  // Paced (9 snippets, one per 5 s), so that the run outlasts the outage and host 2 comes back
  // to work still going on.
  Pipeline p = StartPipeline(&hosts, out.File("store"), {"max_in_flight=8", "rate_hz=0.2"});
  REQUIRE(testing::WaitForPending(out.File("store"), 2));
  hosts.Link(2, false);
  const auto cut = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(30));
  hosts.Link(2, true);
  const auto back = Clock::now();
  CHECK(WaitOrKill(p.writer, std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(p.replay, std::chrono::seconds(60)) == 0);
  // Back in the pool, host 2's worker learns that the dataset is complete and leaves.
  for (ChildProcess* worker : p.workers) CHECK(WaitOrKill(worker, std::chrono::seconds(30)) == 0);
  testing::CheckSameAsReference(out.File("store"));
  // Host 1 saw both workers before the cut, only host 3's from a lease after it until the link
  // came back, and host 2's again afterwards.
  const auto during = leases.RenewedBetween(cut + std::chrono::seconds(4), back);
  const auto after = leases.RenewedBetween(back, Clock::now());
  INFO("during the outage: " << nlohmann::json(during).dump());
  INFO("after it: " << nlohmann::json(after).dump());
  CHECK(leases.RenewedBetween(cut - std::chrono::seconds(30), cut).size() == 2);
  CHECK(during.size() == 1);
  CHECK(after.size() == 2);
}

TEST_CASE("Across hosts: a worker host lost for good, the other worker labels its share",
          "[dds][multi_host]") {
  testing::PipelineScenes();
  Hosts hosts("lost", 3);
  testing::TempDir out;
  // Paced (one snippet per second), so that most snippets are published after the loss: with a
  // static split about half of them would wait for the dead worker forever.
  Pipeline p = StartPipeline(&hosts, out.File("store"), {"max_in_flight=8", "rate_hz=1"});
  REQUIRE(testing::WaitForPending(out.File("store"), 2));
  p.workers[1]->Kill(SIGKILL);  // host 3's processes, never restarted
  CHECK(WaitOrKill(p.writer, std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(p.workers[0], std::chrono::seconds(30)) == 0);
  testing::CheckSameAsReference(out.File("store"));
}

}  // namespace
}  // namespace nbv

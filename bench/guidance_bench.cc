// SPDX-License-Identifier: Apache-2.0
// Live guidance at 10 Hz through DDS (docs/guidance.md, "Speed"): a recording replayed at its own
// pace with one update per frame (sensor_replay pace=realtime, snippets.stride_frames=1) into
// candidate_generator, vin_scorer and guidance_server as separate processes on loopback. Per update
// the end-to-end latency from the snippet's publication to nbv/next_view's arrival here, updates
// that never came (dropped), and every process's CPU share and RSS over time. Targets on 2 cores:
// p99 <= 100 ms, nothing dropped, RSS flat within 10 % after the first minute. Writes
// latency.csv, processes.csv and processes.png (RSS and CPU per process over time) into --out.
// With --fault-every S, candidate_generator, vin_scorer and guidance_server are SIGKILLed in turn
// S, 2S and 3S seconds into the replay and started again at once (as the launch's restart:
// on-failure does); per fault, the time until the page (guidance_server's /state) is stale
// (target 1 s; never, when no pause reaches stale_after_s), the longest pause in nbv/next_view
// after the kill and when it ended (target: within 2 s of the restart), and when the page shows a
// recommendation for a newer snippet again.
//   nbv_bench_guidance --recording DIR --out DIR [--stride 1] [--speed 1] [--fault-every S]
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/proc_status.h"
#include "components/dds/qos_profiles.h"
#include "components/runtime/message_storage.h"
#include "components/runtime/runtime.h"
#include "components/vin_scorer/next_view_message.h"
#include "util/statistics.h"
#include "viz/charts.h"
// After the Eigen users: httplib pulls in resolv.h, whose _res macro breaks Eigen.
#include <httplib.h>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct Process {
  Process(std::string process, pid_t id) : name(std::move(process)), pid(id) {}
  std::string name;
  pid_t pid = -1;
  bool running = true;
  double last_cpu_s = 0;
  std::vector<double> rss_mb, cpu_percent;
};

// User + system CPU seconds of a process (/proc/PID/stat fields 14 and 15); 0 once it is gone.
double CpuSeconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(stat, text);
  const size_t close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// A TCP port free on loopback now (the kernel's pick), for guidance_server to listen on again after
// its restart.
int FreeLoopbackPort() {
  const int socket_fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  if (socket_fd < 0 || bind(socket_fd, reinterpret_cast<sockaddr*>(&address), length) != 0 ||
      getsockname(socket_fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    std::cerr << "nbv_bench_guidance: no free loopback port\n";
    std::exit(1);
  }
  close(socket_fd);
  return ntohs(address.sin_port);
}

// guidance_server's /state, or null while it is unreachable.
nlohmann::json PageState(int port) {
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(0, 200000);
  client.set_read_timeout(1, 0);
  const httplib::Result result = client.Get("/state");
  if (!result || result->status != 200) return nullptr;
  return nlohmann::json::parse(result->body);
}

// One SIGKILL and restart (at once); times after the kill, NaN when it did not happen within
// kFaultWindowS.
constexpr double kFaultWindowS = 10;
struct Fault {
  std::string component;
  double at_s = 0;        // after the start of the replay
  int newest_shown = -1;  // the newest snippet with a recommendation on the page at the kill
  std::chrono::steady_clock::time_point killed;
  double stale_s = NAN;      // the page says stale (or the server is unreachable)
  double page_back_s = NAN;  // the page shows a recommendation for a newer snippet, not stale
  double longest_pause_s = 0, resumed_s = NAN;  // in nbv/next_view as this process receives it
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Live guidance at 10 Hz through DDS: latency, dropped updates, CPU and RSS."};
  std::string recording, out_dir;
  int stride = 1;
  double speed = 1.0;
  app.add_option("--recording", recording, "Recording directory (e.g. nbv_scene export-mps)")
      ->required();
  app.add_option("--out", out_dir, "Output directory: latency.csv, processes.csv, processes.png")
      ->required();
  app.add_option("--stride", stride, "Frames between updates (1: 10 Hz)")
      ->check(CLI::PositiveNumber);
  app.add_option("--speed", speed, "Replay speed (1: the recording's own pace)")
      ->check(CLI::PositiveNumber);
  double fault_every_s = 0;
  app.add_option(
         "--fault-every",
         fault_every_s,
         "SIGKILL and restart candidate_generator, vin_scorer, guidance_server in turn, this "
         "many seconds apart, and time stale and recovery (0: no faults)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  fs::create_directories(out_dir);

  const std::string bin = fs::canonical("/proc/self/exe").parent_path().string();
  setenv("CYCLONEDDS_URI",
         ("file://" + std::string(NBV_SOURCE_DIR) + "/bringup/cyclonedds_loopback.xml").c_str(),
         1);
  if (getenv("NBV_DDS_DOMAIN") == nullptr) setenv("NBV_DDS_DOMAIN", "83", 1);
  setenv("NBV_DDS_TAG", ("guidance" + std::to_string(getpid())).c_str(), 1);
  setenv("GOMP_SPINCOUNT", "20000", 1);
  const std::string stride_set = "snippets.stride_frames=" + std::to_string(stride);

  // This process subscribes before anything is published.
  nbv::dds::Participant participant(nbv::components::DefaultDomainId());
  nbv::dds::Topic topic(participant,
                        &nbv_msgs_msg_dds__NextView__desc,
                        nbv::dds::kNextViewTopic,
                        nbv::dds::WorkItemQos());
  nbv::dds::Reader<nbv_msgs_msg_dds__NextView_> reader(participant, topic, nbv::dds::WorkItemQos());
  nbv::dds::Topic dataset_topic(participant,
                                &nbv_msgs_msg_dds__Dataset__desc,
                                nbv::dds::kDatasetTopic,
                                nbv::dds::WorkItemQos());
  nbv::dds::Reader<nbv_msgs_msg_dds__Dataset_> datasets(
      participant, dataset_topic, nbv::dds::WorkItemQos());

  const int port = FreeLoopbackPort();
  const std::map<std::string, std::vector<std::string>> commands = {
      {"vin_scorer", {bin + "/vin_scorer", "--set", stride_set}},
      {"candidate_generator", {bin + "/candidate_generator", "--set", stride_set}},
      {"guidance_server", {bin + "/guidance_server", "--set", "port=" + std::to_string(port)}}};
  std::vector<Process> processes;
  for (const char* name : {"vin_scorer", "candidate_generator", "guidance_server"})
    processes.emplace_back(name, nbv::bench::Spawn(commands.at(name)));
  std::vector<Fault> faults;
  if (fault_every_s > 0) {
    for (const char* name : {"candidate_generator", "vin_scorer", "guidance_server"}) {
      Fault f;
      f.component = name;
      f.at_s = fault_every_s * static_cast<double>(faults.size() + 1);
      faults.push_back(f);
    }
  }
  size_t fault = 0;  // the next fault to inject or to time
  bool fault_active = false;
  const auto fault_step = [&](std::chrono::steady_clock::time_point start) {
    const auto now = std::chrono::steady_clock::now();
    const auto since = [&](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double>(now - t).count();
    };
    if (fault >= faults.size()) return;
    Fault& f = faults[fault];
    if (!fault_active) {
      if (since(start) < f.at_s) return;
      const nlohmann::json state = PageState(port);
      if (!state.is_null() && !state.at("recommendation").is_null())
        f.newest_shown = state.at("recommendation").at("snippet_id").get<int>();
      for (Process& p : processes) {
        if (p.name != f.component) continue;
        kill(p.pid, SIGKILL);
        waitpid(p.pid, nullptr, 0);
        f.killed = std::chrono::steady_clock::now();
        p.pid = nbv::bench::Spawn(commands.at(p.name));
        p.last_cpu_s = 0;
      }
      fault_active = true;
      return;
    }
    const nlohmann::json state = PageState(port);
    if (std::isnan(f.stale_s) && (state.is_null() || state.at("stale").get<bool>()))
      f.stale_s = since(f.killed);
    const bool fresh = !state.is_null() && !state.at("stale").get<bool>() &&
                       !state.at("recommendation").is_null() &&
                       state.at("recommendation").at("snippet_id").get<int>() > f.newest_shown;
    if (std::isnan(f.page_back_s) && fresh) f.page_back_s = since(f.killed);
    if (since(f.killed) > kFaultWindowS) {
      fault_active = false;
      ++fault;
    }
  };
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the model loads, readers are matched
  processes.emplace_back("sensor_replay",
                         nbv::bench::Spawn({bin + "/sensor_replay",
                                            "--set",
                                            "scene_dirs=" + recording,
                                            "--set",
                                            "pace=realtime",
                                            "--set",
                                            "speed=" + std::to_string(speed),
                                            "--set",
                                            stride_set}));
  Process& replay = processes.back();

  std::vector<double> latency_ms, seconds;
  std::vector<std::chrono::steady_clock::time_point> arrivals;  // of each nbv/next_view
  std::set<int> updated;
  int announced = 0, invalid = 0;
  std::ofstream latency_csv(out_dir + "/latency.csv");
  latency_csv << "snippet_id,valid,end_to_end_ms,scorer_ms\n";
  const auto start = std::chrono::steady_clock::now();
  auto next_sample = start;
  auto next_fault_poll = start;
  // Samples once a second until two samples after the replay has ended (its last
  // recommendations arrive).
  int samples_after_replay = 0;
  while (samples_after_replay < 2) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const int64_t now_ns = nbv::components::WallClockNs();
    reader.Take([&](const nbv_msgs_msg_dds__NextView_& msg) {
      const nbv::guidance::Recommendation r = nbv::components::RecommendationFromMessage(msg);
      // The recommendation's own latency is from the snippet's publication to its writing; the
      // delivery to this subscriber is added.
      const double end_to_end = r.latency_ms + (now_ns - msg.header.stamp_ns) * 1e-6;
      latency_ms.push_back(end_to_end);
      arrivals.push_back(std::chrono::steady_clock::now());
      updated.insert(r.snippet_id);
      invalid += !r.valid;
      latency_csv << r.snippet_id << "," << r.valid << "," << end_to_end << "," << r.latency_ms
                  << "\n";
    });
    datasets.Take([&](const nbv_msgs_msg_dds__Dataset_& msg) {
      announced = 0;
      for (uint32_t i = 0; i < msg.snippets_per_scene._length; ++i)
        announced += msg.snippets_per_scene._buffer[i];
    });
    if (replay.running && std::chrono::steady_clock::now() >= next_fault_poll) {
      fault_step(start);
      next_fault_poll = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
    }
    if (std::chrono::steady_clock::now() < next_sample) continue;
    next_sample += std::chrono::seconds(1);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    for (Process& p : processes) {
      if (p.running && waitpid(p.pid, nullptr, WNOHANG) == p.pid) p.running = false;
      const double cpu = p.running ? CpuSeconds(p.pid) : p.last_cpu_s;
      p.cpu_percent.push_back(100.0 * (cpu - p.last_cpu_s));
      p.last_cpu_s = cpu;
      p.rss_mb.push_back(p.running ? nbv::bench::ProcStatusMb(
                                         "/proc/" + std::to_string(p.pid) + "/status", "VmRSS")
                                   : 0.0);
    }
    samples_after_replay += !replay.running;
    if (seconds.size() % 30 == 0) {
      std::fprintf(stderr,
                   "[nbv_bench_guidance] %.0f s: %zu updates of %d\n",
                   seconds.back(),
                   updated.size(),
                   announced);
    }
  }
  for (Process& p : processes) {
    if (p.running) kill(p.pid, SIGTERM);
  }
  for (Process& p : processes) waitpid(p.pid, nullptr, 0);

  std::ofstream csv(out_dir + "/processes.csv");
  csv << "seconds";
  for (const Process& p : processes) csv << "," << p.name << "_rss_mb," << p.name << "_cpu_percent";
  csv << "\n";
  for (size_t i = 0; i < seconds.size(); ++i) {
    csv << seconds[i];
    for (const Process& p : processes) csv << "," << p.rss_mb[i] << "," << p.cpu_percent[i];
    csv << "\n";
  }
  std::vector<double> sorted = latency_ms;
  std::sort(sorted.begin(), sorted.end());
  const auto quantile = [&](double q) {
    return sorted.empty() ? 0.0 : nbv::QuantileOfSorted(sorted, q);
  };
  std::printf(
      "%s: %d snippets announced, %zu updated (%d dropped, %d invalid), stride %d, speed %.2f\n",
      recording.c_str(),
      announced,
      updated.size(),
      announced - static_cast<int>(updated.size()),
      invalid,
      stride,
      speed);
  std::printf(
      "latency from the snippet's publication to nbv/next_view here: p50 %.1f ms, p99 %.1f "
      "ms, max %.1f ms\n",
      quantile(0.5),
      quantile(0.99),
      sorted.empty() ? 0.0 : sorted.back());
  std::printf("%-20s %12s %16s %14s %10s\n",
              "process",
              "mean CPU %",
              "RSS after 60 s",
              "RSS at end",
              "ratio");
  std::vector<nbv::viz::Series> rss, cpu;
  for (const Process& p : processes) {
    double cpu_sum = 0, rss_end = 0;
    size_t samples = 0, minute = std::min<size_t>(60, p.rss_mb.size() - 1);
    for (size_t i = 0; i < p.rss_mb.size(); ++i) {
      if (p.rss_mb[i] <= 0) continue;
      cpu_sum += p.cpu_percent[i];
      ++samples;
      rss_end = p.rss_mb[i];
    }
    const double rss_minute = p.rss_mb.empty() ? 0 : p.rss_mb[minute];
    std::printf("%-20s %12.1f %16.1f %14.1f %10.3f\n",
                p.name.c_str(),
                samples ? cpu_sum / samples : 0.0,
                rss_minute,
                rss_end,
                rss_minute > 0 ? rss_end / rss_minute : 0.0);
    rss.push_back({p.name, p.rss_mb});
    cpu.push_back({p.name, p.cpu_percent});
  }
  const auto seconds_or = [](double s, const char* otherwise) {
    if (std::isnan(s)) return std::string(otherwise);
    char text[32];
    std::snprintf(text, sizeof(text), "after %.2f s", s);
    return std::string(text);
  };
  for (Fault& f : faults) {
    auto previous = f.killed;
    for (const auto& arrival : arrivals) {
      const double after = std::chrono::duration<double>(arrival - f.killed).count();
      if (after <= 0 || after > kFaultWindowS) continue;
      const double pause = std::chrono::duration<double>(arrival - previous).count();
      if (pause > f.longest_pause_s) {
        f.longest_pause_s = pause;
        f.resumed_s = after;
      }
      previous = arrival;
    }
    std::printf(
        "fault at %.0f s: SIGKILL of %s (restarted at once): page stale %s; longest pause in "
        "nbv/next_view %.2f s, ended %s; page recommending again %s\n",
        f.at_s,
        f.component.c_str(),
        seconds_or(f.stale_s, "never (no pause reached stale_after_s)").c_str(),
        f.longest_pause_s,
        seconds_or(f.resumed_s, "-").c_str(),
        seconds_or(f.page_back_s, "not within 10 s").c_str());
  }
  nbv::viz::SaveLineChart(
      out_dir + "/processes.png",
      seconds,
      rss,
      cpu,
      "Live guidance at 10 Hz: RSS (left, MB) and CPU share (right, % of a core)",
      "seconds");
  return 0;
}

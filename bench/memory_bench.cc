// SPDX-License-Identifier: Apache-2.0
// Memory at scale: labels every scene of a directory through the DDS pipeline (store_writer,
// mesh_oracle, candidate_generator, sensor_replay as separate processes on loopback) and samples
// each component's resident set size as the store grows. A component that holds on to something
// per snippet or per scene shows as a curve that keeps rising; the target is that every component
// stays within 10 % of its RSS after the first 100 stored snippets. Writes rss.csv and rss.png (RSS
// per component over stored snippets) and prints the figures.
//   nbv_bench_memory --scenes DIR --out DIR [--interval-ms 250]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "bench/proc_status.h"
#include "viz/charts.h"

namespace {

namespace fs = std::filesystem;

struct Component {
  Component(std::string component, pid_t process) : name(std::move(component)), pid(process) {}
  std::string name;
  pid_t pid;
  bool running = true;
  std::vector<double> rss_mb;  // one per sample
};

// VmRSS of a running process in MB; 0 once it is gone.
double RssMb(pid_t pid) {
  return nbv::bench::ProcStatusMb("/proc/" + std::to_string(pid) + "/status", "VmRSS");
}

size_t StoredSamples(const std::string& store) {
  size_t count = 0;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(store + "/pending", error))
    count += entry.path().extension() == ".tar" ? 1 : 0;
  return count;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Memory at scale: RSS of every pipeline component while it labels many snippets."};
  std::string scenes_dir, out_dir;
  int interval_ms = 250;
  app.add_option(
         "--scenes", scenes_dir, "Directory of scene directories (e.g. from nbv_sim --count)")
      ->required();
  app.add_option("--out", out_dir, "Output directory: store/, rss.csv, rss.png")->required();
  app.add_option("--interval-ms", interval_ms, "Sampling interval")->check(CLI::Range(20, 10000));
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> scenes;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(scenes_dir, error)) {
    if (entry.is_directory()) scenes.push_back(fs::absolute(entry.path()).string());
  }
  if (error || scenes.empty()) {
    std::cerr << "nbv_bench_memory: " << scenes_dir << ": no scene directories\n";
    return 1;
  }
  std::sort(scenes.begin(), scenes.end());
  std::string scene_list;
  for (const std::string& scene : scenes) scene_list += (scene_list.empty() ? "" : ",") + scene;
  fs::create_directories(out_dir);
  const std::string store = fs::absolute(out_dir).string() + "/store";
  if (fs::exists(store)) {
    std::cerr << "nbv_bench_memory: " << store << " exists; give an empty --out\n";
    return 1;
  }

  const std::string bin = fs::canonical("/proc/self/exe").parent_path().string();
  setenv("CYCLONEDDS_URI",
         ("file://" + std::string(NBV_SOURCE_DIR) + "/bringup/cyclonedds_loopback.xml").c_str(),
         1);
  if (getenv("NBV_DDS_DOMAIN") == nullptr) setenv("NBV_DDS_DOMAIN", "79", 1);
  setenv("NBV_DDS_TAG", ("memory" + std::to_string(getpid())).c_str(), 1);
  std::vector<Component> components = {
      {"store_writer", nbv::bench::Spawn({bin + "/store_writer", "--set", "store_dir=" + store})},
      {"mesh_oracle", nbv::bench::Spawn({bin + "/mesh_oracle"})},
      {"candidate_generator", nbv::bench::Spawn({bin + "/candidate_generator"})},
      {"sensor_replay",
       nbv::bench::Spawn({bin + "/sensor_replay", "--set", "scene_dirs=" + scene_list})}};

  std::vector<double> stored, seconds;
  const auto start = std::chrono::steady_clock::now();
  bool any_running = true;
  size_t last_report = 0;
  while (any_running) {
    std::this_thread::sleep_for(std::chrono::milliseconds(interval_ms));
    any_running = false;
    for (Component& c : components) {
      if (c.running && waitpid(c.pid, nullptr, WNOHANG) == c.pid) c.running = false;
      c.rss_mb.push_back(c.running ? RssMb(c.pid) : 0.0);
      any_running = any_running || c.running;
    }
    stored.push_back(static_cast<double>(StoredSamples(store)));
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (stored.back() >= last_report + 100) {
      last_report = static_cast<size_t>(stored.back());
      std::fprintf(
          stderr, "[nbv_bench_memory] %zu snippets stored, %.0f s\n", last_report, seconds.back());
    }
  }
  // The store finalises into shards at the end (pending/ empties): keep the x axis monotone, and
  // judge growth up to the last sample at which the store still grew (finalising and exiting
  // are not labeling).
  size_t last_growth = 0;
  for (size_t i = 1; i < stored.size(); ++i) {
    if (stored[i] > stored[i - 1]) last_growth = i;
    stored[i] = std::max(stored[i], stored[i - 1]);
  }

  std::ofstream csv(out_dir + "/rss.csv");
  csv << "seconds,stored";
  for (const Component& c : components) csv << "," << c.name << "_rss_mb";
  csv << "\n";
  for (size_t i = 0; i < stored.size(); ++i) {
    csv << seconds[i] << "," << stored[i];
    for (const Component& c : components) csv << "," << c.rss_mb[i];
    csv << "\n";
  }

  // RSS rises and falls with every snippet (buffers of one labeling), so growth is judged on
  // windows: the peak while snippets 100-200 were stored against the peak over the last 100
  // stored (up to the last sample at which the store still grew: finalising and exiting are not
  // labeling).
  const double total = stored[last_growth];
  const auto window_peak = [&](const Component& c, double from, double to) {
    double peak = 0;
    for (size_t i = 0; i <= last_growth; ++i) {
      if (stored[i] >= from && stored[i] < to) peak = std::max(peak, c.rss_mb[i]);
    }
    return peak;
  };
  std::vector<nbv::viz::Series> absolute, relative;
  std::printf("%zu snippets of %zu scenes in %.0f s\n",
              static_cast<size_t>(total),
              scenes.size(),
              seconds[last_growth]);
  std::printf("%-20s %18s %18s %10s %10s\n",
              "component",
              "peak 100-200 MB",
              "peak last 100 MB",
              "ratio",
              "peak MB");
  for (const Component& c : components) {
    absolute.push_back({c.name, c.rss_mb});
    const double early = window_peak(c, 100, 200), late = window_peak(c, total - 100, total + 1);
    const double peak = *std::max_element(c.rss_mb.begin(), c.rss_mb.end());
    std::vector<double> ratio(c.rss_mb.size(), 0.0);
    for (size_t i = 0; i < c.rss_mb.size() && early > 0; ++i) ratio[i] = c.rss_mb[i] / early;
    relative.push_back({c.name, ratio});
    std::printf("%-20s %18.1f %18.1f %10.3f %10.1f\n",
                c.name.c_str(),
                early,
                late,
                early > 0 ? late / early : 0.0,
                peak);
  }
  nbv::viz::SaveLineChart(
      out_dir + "/rss.png",
      stored,
      absolute,
      relative,
      "RSS per component (left, MB) and relative to its peak over snippets 100-200 (right)",
      "snippets stored");
  std::printf("wrote %s/rss.csv and %s/rss.png\n", out_dir.c_str(), out_dir.c_str());
  return 0;
}

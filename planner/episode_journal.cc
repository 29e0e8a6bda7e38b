// SPDX-License-Identifier: Apache-2.0
#include "planner/episode_journal.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::planner {
namespace {

nlohmann::json ToJson(const JournalEntry& e) {
  nlohmann::json line = {
      {"scene_id", e.scene_id}, {"start_snippet", e.start_snippet}, {"step", e.step}};
  if (!e.ended_early.empty()) {
    line["ended_early"] = e.ended_early;
    if (!e.ended_early_rejections.empty())
      line["ended_early_rejections"] = e.ended_early_rejections;
    return line;
  }
  line["candidates"] = e.candidates;
  line["chosen_index"] = e.chosen_index;
  line["shell_index"] = e.shell_index;
  if (e.retraced_poses > 0) line["retraced_poses"] = e.retraced_poses;
  line["T_world_cam_qt"] = e.T_world_cam.ToQt();
  line["decision_ms"] = e.decision_ms;
  return line;
}

JournalEntry FromJson(const nlohmann::json& line) {
  JournalEntry e;
  e.scene_id = line.at("scene_id").get<std::string>();
  e.start_snippet = line.at("start_snippet").get<int>();
  e.step = line.at("step").get<int>();
  if (line.contains("ended_early")) {
    e.ended_early = line.at("ended_early").get<std::string>();
    if (line.contains("ended_early_rejections")) {
      e.ended_early_rejections =
          line.at("ended_early_rejections").get<std::map<std::string, int>>();
      for (const auto& [reason, count] : e.ended_early_rejections) {
        if (count < 0) throw ConfigError("ended_early_rejections: " + reason + " is negative");
      }
    }
    return e;
  }
  e.candidates = line.at("candidates").get<int>();
  e.chosen_index = line.at("chosen_index").get<int>();
  e.shell_index = line.at("shell_index").get<int>();
  e.retraced_poses = line.value("retraced_poses", 0);
  const std::vector<double> qt = line.at("T_world_cam_qt").get<std::vector<double>>();
  if (qt.size() != 7) throw ConfigError("T_world_cam_qt needs 7 numbers");
  for (const double v : qt) {
    if (!std::isfinite(v)) throw ConfigError("T_world_cam_qt is not finite");
  }
  e.T_world_cam = geometry::Rigid3d::FromQt(qt.data());
  e.decision_ms = line.at("decision_ms").get<double>();
  if (e.step < 1 || e.candidates < 1 || e.chosen_index < 0 || e.chosen_index >= e.candidates ||
      e.retraced_poses < 0)
    throw ConfigError("step, candidates, chosen_index or retraced_poses out of range");
  return e;
}

}  // namespace

EpisodeJournal::EpisodeJournal(const std::string& path) : path_(path) {
  const std::string content = std::filesystem::exists(path) ? ReadFile(path) : std::string();
  // A torn last line (no newline) never reached its fsync: drop it.
  const size_t complete = content.rfind('\n') == std::string::npos ? 0 : content.rfind('\n') + 1;
  if (complete < content.size() && truncate(path.c_str(), static_cast<off_t>(complete)) != 0)
    throw SystemError(path + ": cannot drop the torn last line: " + std::strerror(errno));
  size_t begin = 0;
  int line_number = 0;
  while (begin < complete) {
    const size_t end = content.find('\n', begin);
    ++line_number;
    try {
      const JournalEntry entry =
          FromJson(nlohmann::json::parse(content.substr(begin, end - begin)));
      entries_[{entry.scene_id, entry.start_snippet}].push_back(entry);
    } catch (const std::exception& error) {
      throw ParseError(path, line_number, "", std::string("not a journal entry: ") + error.what());
    }
    begin = end + 1;
  }
  file_ = std::fopen(path.c_str(), "ab");
  if (file_ == nullptr) throw SystemError(path + ": cannot open: " + std::strerror(errno));
}

EpisodeJournal::~EpisodeJournal() {
  if (file_ != nullptr) std::fclose(file_);
}

std::vector<JournalEntry> EpisodeJournal::EntriesOf(const std::string& scene_id,
                                                    int start_snippet) const {
  const auto it = entries_.find({scene_id, start_snippet});
  return it == entries_.end() ? std::vector<JournalEntry>{} : it->second;
}

void EpisodeJournal::Append(const JournalEntry& entry) {
  const std::string line = ToJson(entry).dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0 ||
      fsync(fileno(file_)) != 0) {
    throw SystemError(path_ + ": cannot append: " + std::strerror(errno));
  }
  entries_[{entry.scene_id, entry.start_snippet}].push_back(entry);
}

void Replay(const std::vector<JournalEntry>& entries, Episode* episode) {
  for (const JournalEntry& entry : entries) {
    if (episode->done()) break;
    if (entry.step != episode->step() + 1) {
      throw ConfigError("journal entry for step " + std::to_string(entry.step) + " of episode " +
                        entry.scene_id + "/" + std::to_string(entry.start_snippet) +
                        " follows step " + std::to_string(episode->step()));
    }
    if (!entry.ended_early.empty()) {
      episode->EndEarly(entry.ended_early, entry.ended_early_rejections);
      break;
    }
    episode->Take(entry.T_world_cam,
                  entry.candidates,
                  entry.chosen_index,
                  entry.shell_index,
                  entry.retraced_poses,
                  entry.decision_ms);
  }
}

}  // namespace nbv::planner

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geometry/rigid3d.h"
#include "planner/episode.h"

namespace nbv::planner {

// What replaying a step needs: the view taken, bit for bit, and how it was chosen. Or, with
// ended_early set, that the episode stopped there.
struct JournalEntry {
  std::string scene_id;
  int start_snippet = 0;
  int step = 0;
  int candidates = 0, chosen_index = -1, shell_index = -1;
  int retraced_poses = 0;  // StepRecord::retraced_poses; written only when > 0
  geometry::Rigid3d T_world_cam;
  double decision_ms = 0;
  std::string ended_early;
  std::map<std::string, int> ended_early_rejections;  // EpisodeResult's, with ended_early
};

// The durable log of a closed loop's steps (view_executor): one JSON line per step, fsynced
// before the step is published, so a process that dies at any moment redoes at most the step it
// had not logged, and a restart replays the logged steps to the identical state (captures are
// deterministic for the pose). Poses are the quaternion and translation as JSON doubles, which
// round-trip exactly. A torn last line (a crash mid-write) is dropped on open.
class EpisodeJournal {
 public:
  // Opens (creating) the journal; throws ParseError naming the file and line for a line that is
  // not a complete entry, SystemError when it cannot be opened.
  explicit EpisodeJournal(const std::string& path);
  ~EpisodeJournal();
  EpisodeJournal(const EpisodeJournal&) = delete;
  EpisodeJournal& operator=(const EpisodeJournal&) = delete;

  // The logged entries of one episode, in step order.
  std::vector<JournalEntry> EntriesOf(const std::string& scene_id, int start_snippet) const;
  // Appends and fsyncs (durable on return).
  void Append(const JournalEntry& entry);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::map<std::pair<std::string, int>, std::vector<JournalEntry>> entries_;
};

// Brings a fresh episode to the state its journal entries describe (Take of each logged view, or
// EndEarly with the logged rejections). Throws ConfigError when an entry's step is not the
// episode's next.
void Replay(const std::vector<JournalEntry>& entries, Episode* episode);

}  // namespace nbv::planner

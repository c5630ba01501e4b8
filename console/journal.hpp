// What the console remembers of the controller's events, for the windows to show: a bounded
// log of every event (and of the console's own notes: script lines, database writes, refused
// actions), the last recognition with a copy of its grid and ranking, the last registration,
// and the navigation in progress (or the last one) with its plan. The controller keeps only
// its current state; this is the history an operator scrolls through.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"
#include "hal/geometry.hpp"

namespace magellan::console {

struct LogEntry {
  std::uint64_t tick = 0;
  double time_s = 0.0;  // simulated (robot clock)
  controller::core::Severity severity = controller::core::Severity::kInfo;
  std::string what;     // event type, or "console"
  std::string text;
};

// A finished recognition, kept whole: the controller reuses its recognition grid for the next
// sweep.
struct RecognitionRecord {
  std::uint64_t tick = 0;
  controller::core::Recognized answer;
  std::vector<controller::recognition::PlaceScore> ranking;  // best first
  controller::grid::EvidenceGrid grid;  // the recognition grid, centred on the robot
  double seconds = 0.0;                 // wall time of the ticks the job ran in
  int job_ticks = 0;
  std::optional<hal::Pose2> truth_in_room;  // the true pose in the answer's room frame (sim)
};

struct CorrectionRecord {
  std::uint64_t tick = 0;
  bool accepted = false;  // PoseCorrected (true) or RegistrationRejected
  hal::Pose2 before, after;
  controller::localization::RegistrationResult registration;
};

// The navigation in progress or the last one, from the executive's events.
struct NavigationRecord {
  std::string goal;                                 // the destination's name
  std::vector<controller::base::LinkId> plan;       // the current route's links, in order
  double plan_cost = 0.0;
  int replans = 0;
  int links_done = 0, failures = 0;                 // traversals so far
  std::uint64_t started_tick = 0, finished_tick = 0;
  std::string outcome;                              // empty while it runs
  bool arrived = false;
  bool running() const { return outcome.empty(); }
};

class Journal {
 public:
  static constexpr std::size_t kMaxEntries = 2000;  // oldest dropped beyond this
  static constexpr std::size_t kMaxNavigationEntries = 200;

  // One event, after the tick that emitted it (the controller still holds the state it
  // describes); tick counts the session's ticks. job_seconds: the wall time the recognition
  // job has taken so far.
  void record(const controller::core::Event& e, const controller::core::Controller& ctl, std::uint64_t tick,
              double job_seconds, std::optional<hal::Pose2> truth_in_answer_room);
  // The map was reloaded: its ids may name other places now.
  void forget_map_results();
  // A note of the console's own.
  void note(controller::core::Severity s, std::uint64_t tick, double time_s, std::string text);

  const std::deque<LogEntry>& entries() const { return entries_; }
  std::uint64_t total() const { return total_; }  // entries ever added
  const std::optional<RecognitionRecord>& recognition() const { return recognition_; }
  const std::optional<CorrectionRecord>& correction() const { return correction_; }
  const std::optional<CorrectionRecord>& registration() const { return registration_; }
  const std::optional<NavigationRecord>& navigation() const { return navigation_; }
  // The navigation events alone (also in entries()), the newest last.
  const std::deque<LogEntry>& navigation_log() const { return navigation_log_; }

 private:
  void add(LogEntry e);
  void record_navigation(const controller::core::Event& e, const controller::core::Controller& ctl,
                         std::uint64_t tick);

  std::deque<LogEntry> entries_;
  std::uint64_t total_ = 0;
  std::optional<RecognitionRecord> recognition_;
  std::optional<CorrectionRecord> correction_;    // the last accepted registration
  std::optional<CorrectionRecord> registration_;  // the last registration, either way
  std::optional<NavigationRecord> navigation_;
  std::deque<LogEntry> navigation_log_;
};

// One line about an event, with names from the map.
std::string describe(const controller::core::Event& e, const controller::map::WorldMap& map);

}  // namespace magellan::console

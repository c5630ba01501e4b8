// `magellan experiment` and `magellan navigate`: the paper's protocol (section 3) on a
// simulated world. Teach (or load) the map, then for each [[task]] put the robot down near
// the start place's centre with an unknown heading, people walking, and let the controller's
// executive navigate to the goal place: start recognition, plan, traversals with arrival
// confirmation, re-plans. The host watches the simulated truth only to judge: recognition and
// arrival errors, the path against the shortest collision-free route, contacts with walls,
// furniture and people. Optionally a door is closed after teaching (and opened again after
// some tasks), or the robot is carried to another room mid-task.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "controller/core/messages.hpp"
#include "hal/sim/fault.hpp"
#include "host/tick_observer.hpp"

namespace magellan::host::sim {

struct ExperimentOptions {
  std::string world = "ncarai";
  std::string db;               // empty: taught in memory, nothing stored
  int task_limit = 0;           // 0: all tasks
  std::string layout;           // applied after teaching
  std::string block;            // door closed after teaching
  int reopen_after = -1;        // the door opens again after this many tasks (-1: never)
  double kidnap_at_s = -1.0;    // into each task, the robot is carried to another room
  int repeat = 1;               // the task list this many times
  bool people = true;
  std::vector<hal::sim::Fault> faults;  // armed after teaching, after the world's [[fault]] tables
                                        // (docs/faults.md)
  std::uint64_t seed = 1;
  double task_timeout_s = 1200.0;
  // One trip instead of the world's tasks (magellan navigate): from (empty: the world's
  // start pose) to `to`.
  std::string trip_from;
  std::string trip_to;
  ObserverFactory observe;  // watches every tick of the run, teaching included (--record)
};

// The outcome of a task whose robot said "arrived" away from the goal (TaskRecord::succeeded).
inline constexpr const char* kFalseArrival = "false arrival";

struct TaskRecord {
  int index = 0;
  std::string from, to;
  std::string outcome;               // the executive's NavigationFinished outcome
  bool succeeded = false;            // arrived, confirmed, and truly within the goal place's
                                     // recognition window (else outcome "false arrival")
  bool start_recognized = false;     // the first recognition named the start place
  // The start place told, at once or with context: "recognized" (the first recognition),
  // "short move" (recognized a step away), "arrival" (the start was a hypothesis among
  // look-alikes that its first arrival settled); empty: never, or told wrongly.
  std::string start_identified_by;
  bool start_identified() const { return !start_identified_by.empty(); }
  double start_err_in = -1.0, start_err_deg = -1.0;  // its pose against the truth
  double arrival_err_in = -1.0, arrival_err_deg = -1.0;  // final pose estimate against truth
  double arrival_offset_in = -1.0;   // true distance from the goal place's centre at the end
  int links = 0, failures = 0, replans = 0;
  double path_m = 0.0, shortest_m = -1.0, path_ratio = -1.0;
  double sim_s = 0.0;
  int collisions = 0;
  // People kept standing by the robot in their way (simulator truth): person-seconds, and
  // how many gave up and turned round.
  double people_waited_s = 0.0;
  int people_turned_back = 0;
  bool used_blocked = false;         // a blocked link was attempted in this task
  int blocked_failures = 0;          // failed attempts on blocked links in this task
  double kidnapped_at_s = -1.0;      // task time of the kidnap (-1: none)
  double noticed_after_s = -1.0;     // kidnap to the first LostDetected or failed traversal
                                     // (the executive stops and recognizes again)
  std::vector<std::string> visited;  // places confirmed in order (the start first)
};

struct LinkChangeRecord {
  int task = 0;
  std::string from, to, reason;
  double before = 0.0, after = 0.0;
};

struct ExperimentResult {
  std::string world;
  bool loaded = false;               // the map came from the database
  std::int64_t run_id = 0;           // link_events rows carry it (0: no database)
  std::vector<TaskRecord> tasks;
  std::vector<LinkChangeRecord> changes;
  std::vector<std::string> blocked_links;  // "from -> to" crossing the blocked door
  int attempts_before_reroute = -1;  // failures on blocked links before the first task that
                                     // needed the door and went round without trying it
  double wall_s = 0.0;               // the tasks, not teaching
  std::vector<hal::sim::Fault> faults;  // armed for the tasks: the world's, then the options'
  int succeeded() const;
  int collisions() const;
  double people_waited_s() const;
  int people_turned_back() const;
};

// Every event of the run with its task index, for a host that prints them.
using ExperimentSink = std::function<void(int task, const controller::core::Event&,
                                          const std::string& text)>;

ExperimentResult run_experiment(const ExperimentOptions& options, const ExperimentSink& sink = nullptr);

}  // namespace magellan::host::sim

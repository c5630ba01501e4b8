// The navigation executive's options and state (paper 2.5 and 3): a state machine stepped
// inside the controller's tick (controller_navigation.cpp). It recognizes the start place,
// plans over the place network, traverses link after link with the reactive driver, halts at
// odometric arrival, confirms the place by recognition, teaches the network the outcome and
// re-plans after a failure; it watches localization and, when the robot seems lost, stops
// and recognizes globally.
#pragma once

#include <array>
#include <cstdint>

#include "controller/base/ids.hpp"
#include "controller/base/option_check.hpp"
#include "controller/core/messages.hpp"
#include "controller/navigation/place_network.hpp"
#include "controller/recognition/recognizer.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::core {

struct ExecutiveOptions {
  // Odometric arrival: within this of the place's centre the robot halts and recognizes. A
  // place is recognized within the search window (5 cells, 0.6 m) of its centre.
  double arrive_m = 0.12;
  // Near enough to recognize: within near_m of the centre, a robot that has not got
  // near_progress_m closer for near_stall_s (someone standing on the place, a chair pushed
  // onto it), or whose leg would time out or fail for no progress, halts and recognizes where
  // it is -- well inside the search window, which a person cannot block.
  double near_m = 0.35;
  double near_progress_m = 0.05;
  double near_stall_s = 5.0;
  // A link's time limit: base plus per metre of its length (driving at a third of cruise
  // speed, plus a minute of waiting for people and turning).
  double link_time_base_s = 60.0;
  double link_time_per_m_s = 7.5;
  // No progress: the distance to the place has not shrunk by progress_m for no_progress_s
  // (a closed door; a person waits at most a few seconds and turns round).
  double no_progress_s = 30.0;
  double progress_m = 0.25;
  // Lost: this many registrations rejected in a row while driving (about one every metre:
  // the short-term grids mature every 8 ft, three staggered).
  int lost_rejections = 4;
  // A pose registered within this much travel, no registration rejected since, is trusted
  // over a re-localization that contradicts it or answers nothing: the robot goes on from the
  // nearest place by that pose. A failed link's return that did not get to its place sweeps
  // off the place's centre, where a sweep can match a place at a pose the robot is not at.
  double trust_travel_m = 3.0;
  // Pose prior of arrival and re-localization recognitions (paper 2.3: the robot knew
  // roughly where it was).
  double prior_sigma_m = 0.5;
  // A short move to tell look-alike places apart (within the recognition window), at most
  // short_moves times before the answer "ambiguous".
  double short_move_m = 0.35;
  int short_moves = 2;
  // Re-localization attempts (short moves between) before giving up.
  int relocalize_attempts = 3;
  // Re-plans in one navigation before giving up.
  int max_replans = 12;
  // Share of a link between rooms after which the next room's grid becomes active.
  double room_switch_fraction = 0.5;
};

void check(const ExecutiveOptions& o, const base::OptionCheck& c);

// The closest a leg has come to its end, and when it last came `step` closer.
struct ProgressWatch {
  double best_m = 0.0;
  std::uint64_t since_us = 0;
  void restart(double m, std::uint64_t now_us) { best_m = m, since_us = now_us; }
  void update(double m, double step, std::uint64_t now_us) {
    if (m + step <= best_m) restart(m, now_us);
  }
  double stalled_s(std::uint64_t now_us) const { return static_cast<double>(now_us - since_us) * 1e-6; }
};

// The executive's state (hashed by the controller).
struct NavState {
  NavPhase phase = NavPhase::kIdle;
  std::uint32_t command_id = 0;
  PlaceId goal;
  PlaceId current;            // where the robot was last recognized (invalid: unknown)
  navigation::Route route;
  int route_index = 0;
  int replans = 0;
  int links_done = 0;
  int failures = 0;
  // The link being driven (or the leg of a short move / return).
  base::LinkId link;
  PlaceId target;
  RoomId target_room;         // the room the target place is in
  bool switch_pending = false;
  hal::Vec2 from;             // leg's line, active room frame
  hal::Vec2 to;
  std::uint64_t leg_started_us = 0;
  double leg_limit_s = 0.0;
  double leg_start_distance_m = 0.0;
  // Progress towards the leg's end: by progress_m, and within near_m by near_progress_m.
  ProgressWatch progress;
  ProgressWatch near;
  // Recognition the executive waits for.
  bool awaiting = false;
  bool approaching = false;   // the confirming recognition ends an approach (nav_approach)
  int approaches = 0;         // approaches to the goal in this navigation
  bool with_prior = false;
  int attempts = 0;           // short moves / re-localizations so far
  // Ambiguity at the start: the candidates and the pose (odometry) they were seen at.
  std::array<recognition::Candidate, recognition::kMaxCandidates> candidates{};
  int candidate_count = 0;
  hal::Pose2 candidates_at;
  NavPhase after_move = NavPhase::kRecognizingStart;  // what the short move serves
  int rejections_in_row = 0;  // registrations rejected since the last accepted one
  bool registered = false;    // a registration was accepted since the robot was last lost ...
  double registered_at_m = 0.0;  // ... at this odometry distance
  // The start is a hypothesis: look-alike places a short move cannot tell apart. The first
  // link is driven from the best candidate and its arrival recognized globally; only a
  // recognized arrival settles where the robot started, and nothing is learned before.
  bool hypothesis = false;
  // The hypothesis (the best candidate, its room and pose at the start sweep): with the start's
  // candidates kept, each candidate predicts where the robot is at the arrival, so that an
  // ambiguous arrival with exactly one candidate consistent with one of them settles both.
  RoomId hypothesis_room;
  hal::Pose2 hypothesis_pose;
  // The start place each kept candidate stands for (itself at the start; through a chain of
  // look-alike arrivals, the start candidate it descends from).
  std::array<PlaceId, recognition::kMaxCandidates> origins{};
};

}  // namespace magellan::controller::core

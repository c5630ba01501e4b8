// Plain records the stores read and write. They mirror the schema (migrations.cpp) with names
// instead of row ids, and know nothing of the controller's in-memory classes: the host
// converts between them and the controller's grids and network.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/geometry.hpp"

namespace magellan::storage {

inline constexpr std::size_t kMaxNameLength = 39;  // room and place names; fits base::Name
inline constexpr int kMaxGridSide = 4096;           // cells; larger sides are refused as corrupt
// |x| and |y| of every stored pose, transform and grid origin, m: a building fits well inside,
// and world files have the same bound, so anything beyond is damage or a unit slip.
inline constexpr double kMaxCoordinate_m = 1000.0;
// Largest stored grid cell, m: an evidence grid of coarser cells holds no usable evidence.
inline constexpr double kMaxResolution_m = 10.0;

// An evidence grid (docs/recognition.md) as stored. Cell (cx, cy) is cells[cy * width + cx];
// cx grows along the grid frame's x axis, cy along its y axis, and the grid frame's origin is
// the centre of the grid, so cell (cx, cy) is centred at
// ((cx + 0.5 - width / 2) * resolution_m, (cy + 0.5 - height / 2) * resolution_m).
struct GridRecord {
  std::string kind = "room";        // "room", "place", "recognition" or "short_term"
  int width = 0;                    // cells along x, 1..kMaxGridSide
  int height = 0;                   // cells along y, 1..kMaxGridSide
  double resolution_m = 0.0;        // edge of one cell, m
  hal::Pose2 origin;                // pose of the grid centre (grid frame) in its room frame
  double prior = 0.5;               // occupancy probability a cell value of 0 stands for
  std::vector<std::int16_t> cells;  // log-odds fixed point; 0 prior, > 0 occupied, < 0 free

  bool operator==(const GridRecord&) const = default;
};

struct RoomRecord {
  std::string name;   // unique, 1..kMaxNameLength characters
  std::string frame;  // id of the room's frame (grid and place poses); empty: "room/<name>"
  GridRecord grid;    // the room grid (kind "room")

  bool operator==(const RoomRecord&) const = default;
};

struct PlaceRecord {
  std::string name;          // unique over all rooms, 1..kMaxNameLength characters
  std::string room;          // the room whose frame pose_in_room is in
  hal::Pose2 pose_in_room;   // m, rad
  GridRecord grid;           // the place grid (kind "place")

  bool operator==(const PlaceRecord&) const = default;
};

// The rigid transform between two adjacent rooms: from_to is the pose of the `to` room's
// frame in the `from` room's frame (it maps points in `to` coordinates into `from`).
struct RoomTransform {
  std::string from;
  std::string to;
  hal::Pose2 from_to;

  bool operator==(const RoomTransform&) const = default;
};

// A directed link of the place network (docs/storage.md).
struct LinkRecord {
  std::string from;         // place name
  std::string to;           // place name
  double confidence = 1.0;  // in (0, 1]
  int successes = 0;        // traversals that arrived
  int failures = 0;         // traversals that failed

  bool operator==(const LinkRecord&) const = default;
};

// A traversal's outcome, or a recovery (a failed link's confidence rising again with time or
// with successes nearby: no traversal counted).
enum class LinkOutcome { kSuccess, kFailure, kRecovery };
const char* to_string(LinkOutcome outcome);  // "success" / "failure" / "recovery"

// One change of a link's confidence after a traversal.
struct LinkEvent {
  std::int64_t run_id = 0;     // the run it happened in; 0: outside any recorded run
  std::int64_t tick = 0;       // controller tick of the outcome
  std::string from;            // place name
  std::string to;              // place name
  LinkOutcome outcome = LinkOutcome::kSuccess;
  double before = 1.0;         // confidence before the outcome
  double after = 1.0;          // confidence after it

  bool operator==(const LinkEvent&) const = default;
};

// One execution of the program against the database.
struct RunRecord {
  std::int64_t id = 0;          // assigned by RunStore::start_run
  std::string started_at;       // ISO-8601 text given by the host (the library has no clock)
  std::string world;            // world name or file, or the robot's name on hardware
  std::uint64_t seed = 0;       // simulator seed (0 on hardware)
  std::string program_version;  // e.g. "0.1.0"
  std::string options;          // the options in effect, as text (TOML or the command line)

  bool operator==(const RunRecord&) const = default;
};

// The outcome of one place recognition (paper 2.3).
struct RecognitionRecord {
  std::int64_t run_id = 0;
  std::int64_t tick = 0;
  std::string place;        // best place; empty when none was found
  hal::Pose2 pose;          // robot pose found, in the place's room frame
  double score = 0.0;       // best match score
  double runner_up = 0.0;   // second best score
  double margin = 0.0;      // score - runner_up, as the controller judged it
  std::string outcome;      // "recognized", "ambiguous" or "not_recognized"

  bool operator==(const RecognitionRecord&) const = default;
};

}  // namespace magellan::storage

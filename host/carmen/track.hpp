// The host's view of a CARMEN log's truth (the corrected poses): where the robot went, in the
// frame of the one room the building is mapped into, which stretches are new ground and
// which go over ground it covered before. The controller never sees any of it.
#pragma once

#include <cstdint>
#include <vector>

#include "controller/base/option_check.hpp"
#include "hal/carmen/carmen_log.hpp"
#include "hal/geometry.hpp"

namespace magellan::host::carmen {

struct TrackOptions {
  // A scan is on new ground when no scan taken more than revisit_gap_m of travel earlier lies
  // within revisit_radius_m of it (the robot's own recent way does not count): the first
  // traversal of each stretch of the building. 1.5 m holds a return along the same corridor;
  // 10 m keeps a turn on the spot or a U-turn at a dead end out.
  double revisit_radius_m = 1.5;
  double revisit_gap_m = 10.0;
  // The room grid covers the robot's way with this margin and the laser returns between
  // these percentiles along x and y (a few returns through windows or doors go far beyond
  // the building).
  double margin_m = 5.0;
  double return_percentile = 0.1;  // % at each end
  int max_room_cells = 2048;       // room grids larger than this are refused (memory)
};

// Limits of every field (controller/base/option_check.hpp).
void check(const TrackOptions& o, const controller::base::OptionCheck& c);

// The building's frame: the room frame has the log frame's axes, its origin at the centre of
// what the robot saw; the room grid covers it.
struct RoomFrame {
  hal::Pose2 in_log;  // pose of the room frame in the log frame (a translation)
  int width = 0;      // room grid cells, even
  int height = 0;
  double resolution_m = 0.0;
};

struct Track {
  std::vector<hal::Pose2> poses;   // the robot at each scan (corrected), room frame
  std::vector<double> distance_m;  // path length at each scan
  std::vector<bool> new_ground;    // see TrackOptions::revisit_radius_m
  RoomFrame room;
  // Runs of consecutive new-ground scans [first, last]: the first traversal, taught.
  struct Run {
    int first = 0;
    int last = 0;
  };
  std::vector<Run> new_runs() const;
  int scans() const { return static_cast<int>(poses.size()); }
};

// Builds the track of a log for grids of the given resolution. Throws std::runtime_error when
// the building needs a room grid larger than max_room_cells.
Track make_track(const hal::carmen::CarmenLog& log, double resolution_m, const TrackOptions& options = {});

}  // namespace magellan::host::carmen

// The controller's options: every capacity it reserves at construction and the parameters of
// its skeleton behaviour. Validated before anything is allocated (docs/architecture.md).
#pragma once

#include <cstdint>

#include "controller/core/frame_guard.hpp"
#include "controller/core/sensor_health.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/sensor_fuser.hpp"
#include "controller/localization/localizer.hpp"
#include "controller/motion/goto_pose.hpp"
#include "controller/motion/sweep.hpp"
#include "controller/navigation/reactive_driver.hpp"
#include "controller/core/executive.hpp"
#include "controller/recognition/recognizer.hpp"

namespace magellan::controller::core {

// Hard limits of the capacities: what the fixed-size indices and the validation allow. The
// capacities themselves are sized by the host from what it loads (a world or a stored map),
// and everything is reserved before the first tick.
inline constexpr int kMaxRooms = 64;
inline constexpr int kMaxPlaces = 4096;
inline constexpr int kMaxLinks = 65536;

struct ControllerOptions {
  // Capacities, reserved at construction. The defaults fit the built-in worlds; hosts size
  // them from the world or map they load (host::capacities_for).
  int max_rooms = 8;             // rooms with a room grid
  int max_places = 32;           // places with a place grid
  int max_links = 128;           // directed links in the place network
  int short_term_grids = 3;      // short-term grids alive at once (paper 2.4)
  int inbox_capacity = 32;       // commands queued between ticks
  int outbox_capacity = 256;     // events queued until the host drains them

  // Geometry of every evidence grid (room, place, recognition, short-term): 128 x 128 cells
  // over 50 ft x 50 ft by default (paper 3.1).
  grid::EvidenceGridOptions grid;
  // Size of the room grids in cells of `grid` (its resolution and evidence limits); 0: as
  // `grid`. A building mapped from one laser log is larger than 50 ft (ACES is about 60 m
  // across), and one grid per room keeps registration and maps as they are; max_rooms grids
  // of this size are reserved at construction, so a host sizes it from the largest room it
  // will hold. Place, recognition and short-term grids keep `grid`'s size: recognition cost
  // grows with their area, and registration only scores the short-term grid's footprint.
  int room_width = 0;
  int room_height = 0;
  // Laser scans that a place or recognition stretch (a Stretch in TeachPlace / Recognize: the
  // grid fused while the robot travels, for a fixed laser that cannot sweep) may take before
  // its centre scan. They are held until the pose at the centre, which the grid is centred
  // on, is known; a stretch needing more is refused. 0: such stretches are refused.
  int stretch_capacity = 0;

  // The geometry of the room grids (grid with room_width / room_height when set).
  grid::EvidenceGridOptions room_grid() const {
    grid::EvidenceGridOptions g = grid;
    if (room_width > 0) g.width = room_width;
    if (room_height > 0) g.height = room_height;
    return g;
  }
  grid::SensorFuserOptions fusion;          // sensor models
  grid::SonarGateOptions sonar_gate;        // sweeps: sonar ranges the laser contradicts dropped
  motion::SweepOptions sweep;               // turret sweep at viewpoints and places
  recognition::RecognizerOptions recognition;
  // How far from a place's centre recognition looks for it (the search window, m): within it
  // a sweep can be recognized at the place, and an arrival is one.
  double recognition_window_m() const { return recognition.search.search.window_cells * grid.resolution_m; }
  // Work units (match evaluations, rotated copies) a job may spend in one tick.
  std::int64_t job_budget_per_tick = 60000;
  motion::MotionOptions motion;
  // Continuous localization: short-term grids, registration, map adaptation (paper 2.4).
  localization::LocalizerOptions localization;
  // Navigation (paper 2.5): the place network's update rule, the reactive behaviours and
  // their arbiter (controller/navigation), and the executive that runs a trip.
  navigation::NavigationOptions navigation;
  ExecutiveOptions executive;
  // Failsafes on the input (docs/faults.md): frames not used, readings dropped, stale input
  // stopping the robot; sensors judged faulty and left out.
  FrameGuardOptions guard;
  SensorHealthOptions health;
};

// Limits of every field (base::OptionCheck); the controller's constructor validates.
void check(const ControllerOptions& o, const base::OptionCheck& c);

}  // namespace magellan::controller::core

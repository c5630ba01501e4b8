// The controller's options: every capacity it reserves at construction and the parameters of
// its skeleton behaviour. Validated before anything is allocated (DESIGN.md section 3).
#pragma once

#include <cstdint>

#include "controller/core/goto_pose.hpp"
#include "controller/core/sweep.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/sensor_fuser.hpp"
#include "controller/localization/localizer.hpp"
#include "controller/recognition/recognizer.hpp"

namespace magellan::controller::core {

struct ControllerOptions {
  // Capacities (fixed at construction).
  int max_rooms = 8;             // rooms with a room grid
  int max_places = 32;           // places with a place grid
  int max_links = 128;           // directed links in the place network
  int short_term_grids = 3;      // short-term grids alive at once (paper 2.4)
  int inbox_capacity = 32;       // commands queued between ticks
  int outbox_capacity = 256;     // events queued until the host drains them

  // Geometry of every evidence grid (room, place, recognition, short-term): 128 x 128 cells
  // over 50 ft x 50 ft by default (paper 3.1).
  grid::EvidenceGridOptions grid;
  grid::SensorFuserOptions fusion;          // sensor models
  grid::SonarGateOptions sonar_gate;        // sweeps: sonar ranges the laser contradicts dropped
  SweepOptions sweep;                       // turret sweep at viewpoints and places
  recognition::RecognizerOptions recognition;
  // Work units (match evaluations, rotated copies) a job may spend in one tick.
  std::int64_t job_budget_per_tick = 60000;
  MotionOptions motion;
  // Continuous localization: short-term grids, registration, map adaptation (paper 2.4).
  localization::LocalizerOptions localization;

  // Throws std::invalid_argument naming the first field out of range and its limits.
  void validate() const;
};

}  // namespace magellan::controller::core

// The controller's options: every capacity it reserves at construction and the parameters of
// its skeleton behaviour. Validated before anything is allocated (DESIGN.md section 3).
#pragma once

#include <cstdint>

namespace magellan::controller::core {

struct MotionOptions {
  double cruise_speed_mps = 0.40;       // translation speed on open floor
  double creep_speed_mps = 0.05;        // slowest approach speed near a goal
  double slow_down_distance_m = 0.60;   // start slowing this far from the goal
  double arrive_tolerance_m = 0.05;     // goal reached inside this distance
  double heading_tolerance_rad = 0.02;  // final heading reached inside this error
  double turn_in_place_rad = 0.50;      // steering error above which the robot stops to turn
  double steering_gain = 2.5;           // steering rate per rad of heading error (1/s)
  double turret_gain = 3.0;             // turret rate per rad of turret-to-steering error (1/s)
  double goal_timeout_s = 180.0;        // a goal not reached in this time fails
  double backoff_distance_m = 0.20;     // how far to back away after a bump
  double backoff_speed_mps = 0.10;      // backing speed
  int max_bumps_per_goal = 6;           // a goal fails after this many bumps
};

struct ControllerOptions {
  // Capacities (fixed at construction).
  int max_rooms = 8;             // rooms with a room grid
  int max_places = 32;           // places with a place grid
  int max_links = 128;           // directed links in the place network
  int grid_cells = 128;          // width and height of every evidence grid, in cells
  double grid_resolution_m = 15.24 / 128.0;  // 50 ft over 128 cells (paper 3.1)
  int short_term_grids = 3;      // short-term grids alive at once (paper 2.4)
  int inbox_capacity = 32;       // commands queued between ticks
  int outbox_capacity = 256;     // events queued until the host drains them

  MotionOptions motion;

  // Throws std::invalid_argument naming the first field out of range and its limits.
  void validate() const;
};

}  // namespace magellan::controller::core

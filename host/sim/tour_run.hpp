// `magellan sim`: the world's scripted tour driven with go-to-pose on odometry alone, and how
// far dead reckoning drifted from the simulated truth.
#pragma once

#include <cstdint>
#include <functional>

#include "hal/robot_config.hpp"
#include "hal/sim/simulator.hpp"

namespace magellan::host::sim {

struct TourRun {
  hal::sim::SimStats stats;  // distance, reading counts, specular echoes
  double odometry_error_m = 0.0;
  double odometry_heading_error_deg = 0.0;
  std::uint64_t goals_reached = 0, goals_failed = 0, bumps = 0;
  double simulated_s = 0.0;  // whole control periods driven: `seconds` rounded to the period
};

// Drives the tour for `seconds` of simulated time; progress(ticks done, ticks in all).
TourRun run_tour(const hal::sim::World& world, const hal::RobotConfig& robot, double seconds,
                 std::uint64_t seed, bool people,
                 const std::function<void(std::uint64_t, std::uint64_t)>& progress);

}  // namespace magellan::host::sim

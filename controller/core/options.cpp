#include "controller/core/options.hpp"

#include <stdexcept>
#include <string>

namespace magellan::controller::core {

namespace {
template <typename T>
void check(const char* name, T v, T lo, T hi) {
  if (!(v >= lo && v <= hi))
    throw std::invalid_argument("controller option " + std::string(name) + " = " +
                                std::to_string(v) + " is out of range [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}
}  // namespace

void ControllerOptions::validate() const {
  check("max_rooms", max_rooms, 1, 64);
  check("max_places", max_places, 1, 4096);
  check("max_links", max_links, 1, 65536);
  if (const char* e = grid::validate(grid)) throw std::invalid_argument(std::string("controller option grid: ") + e);
  if (grid.width % 2 != 0 || grid.height % 2 != 0)
    throw std::invalid_argument("controller option grid: width and height must be even");
  sweep.validate();
  if (const char* e = grid::validate(sonar_gate))
    throw std::invalid_argument(std::string("controller option sonar_gate: ") + e);
  recognition.validate();
  if (const char* e = localization::validate(localization))
    throw std::invalid_argument(std::string("controller option localization: ") + e);
  check("job_budget_per_tick", job_budget_per_tick, std::int64_t{1}, std::int64_t{1} << 40);
  check("short_term_grids", short_term_grids, 1, 16);
  check("inbox_capacity", inbox_capacity, 1, 4096);
  check("outbox_capacity", outbox_capacity, 1, 65536);
  check("motion.cruise_speed_mps", motion.cruise_speed_mps, 0.01, 5.0);
  check("motion.creep_speed_mps", motion.creep_speed_mps, 0.001, motion.cruise_speed_mps);
  check("motion.slow_down_distance_m", motion.slow_down_distance_m, 0.0, 10.0);
  check("motion.arrive_tolerance_m", motion.arrive_tolerance_m, 0.001, 1.0);
  check("motion.heading_tolerance_rad", motion.heading_tolerance_rad, 0.0001, 1.0);
  check("motion.turn_in_place_rad", motion.turn_in_place_rad, 0.01, 3.2);
  check("motion.steering_gain", motion.steering_gain, 0.01, 100.0);
  check("motion.turret_gain", motion.turret_gain, 0.0, 100.0);
  check("motion.goal_timeout_s", motion.goal_timeout_s, 1.0, 1e6);
  check("motion.backoff_distance_m", motion.backoff_distance_m, 0.0, 2.0);
  check("motion.backoff_speed_mps", motion.backoff_speed_mps, 0.01, 2.0);
  check("motion.backoff_timeout_s", motion.backoff_timeout_s, 0.1, 600.0);
  check("motion.max_bumps_per_goal", motion.max_bumps_per_goal, 1, 1000);
}

}  // namespace magellan::controller::core

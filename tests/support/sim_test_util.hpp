// Small helpers shared by the simulator tests: building a simulator, driving it, statistics.
#pragma once

#include <cmath>
#include <vector>

#include "hal/io/robot_config_file.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/support/test_worlds.hpp"

namespace magellan::hal::sim::test {

inline hal::RobotConfig robot() { return hal::io::default_robot_config(); }

// The built-in [sim] configuration without sensor faults, so averages are of noise alone.
inline SimConfig noisy_no_faults() {
  SimConfig c = default_sim_config();
  c.sonar.dropout_probability = 0.0;
  c.sonar.crosstalk_probability = 0.0;
  c.ir.dropout_probability = 0.0;
  c.laser.dropout_probability = 0.0;
  return c;
}

inline hal::CommandFrame drive(double v, double w = 0.0, double turret = 0.0) {
  hal::CommandFrame c;
  c.translation_mps = v;
  c.steering_radps = w;
  c.turret_radps = turret;
  return c;
}

// Runs n periods with one command.
inline void run(Simulator& sim, const hal::CommandFrame& c, int n) {
  for (int i = 0; i < n; ++i) {
    sim.write(c);
    sim.advance();
  }
}

struct Stats {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation
  int n = 0;
};

inline Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  return s;
}

// Acceptance bands at four standard errors (a false alarm about once in 16,000): the mean of
// n draws of a law with standard deviation sigma, and the sample standard deviation of
// normal draws (its standard error is sigma / sqrt(2 (n - 1))).
inline double mean_tolerance(double sigma, int n) { return 4.0 * sigma / std::sqrt(n); }
inline double sd_tolerance(double sigma, int n) { return 4.0 * sigma / std::sqrt(2.0 * (n - 1)); }

}  // namespace magellan::hal::sim::test

// Laser-gated sonar for sweeps. A sonar reports the first echo it hears in its cone; when the
// nearest surface in the cone is oblique, the sound glances off it and the echo that comes back
// is from farther away, often by way of another wall (specular reflection, paper 2.2.1). Its
// occupied arc then lies beyond the wall, where nothing is, and such arcs repeat from sweep to
// sweep with the same geometry, so place grids and recognition grids agree on them at the
// wrong transform. The laser sees the near surface at the same viewpoint (a sweep holds the
// base still), so a sonar range beyond the nearest laser return inside the sonar's cone is
// one the sonar did not hear directly: the gate drops it. Readings with no laser return in
// their cone pass unchanged.
//
// A sweep takes its sonar sets before its laser sets (paper 3.1), so sonar readings are held
// until the laser sets are in, then fused (fixed capacity, no allocation after construction).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/sonar_model.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::grid {

struct SonarGateOptions {
  bool enabled = true;
  // A sonar range (from the robot's centre) this much beyond the nearest laser return in its
  // cone is dropped: sonar range noise and the cone's curvature stay inside it.
  double tolerance_m = 0.3;
};

// Limits of every field (base::OptionCheck).
void check(const SonarGateOptions& o, const base::OptionCheck& c);

struct SonarGateCounts {
  int fused = 0;    // readings fused
  int dropped = 0;  // readings beyond the laser's nearest surface in their cone
  int cells = 0;    // cell updates
  int excluded = 0; // readings of transducers excluded as faulty (SensorMask) before the fuse
};

class SonarGate {
 public:
  static constexpr int kBins = 720;  // laser returns by bearing from the robot, 0.5 deg bins

  // Holds up to `capacity` sonar readings per sweep. Throws std::invalid_argument on invalid
  // options.
  SonarGate(const SonarGateOptions& options, int capacity);

  // A new sweep whose robot centre is `centre` (grid frame).
  void begin(const hal::Vec2& centre);
  // Holds one sonar reading: transducer pose (grid frame), range and the transducer's index
  // (-1: unknown). False when full.
  bool hold_sonar(const hal::Pose2& sensor, double range_m, int transducer = -1);
  // Records one laser ray: emitter pose (grid frame), range, and whether it hit something
  // (a ray at max range saw nothing and says nothing about where surfaces are).
  void add_laser(const hal::Pose2& emitter, double range_m, bool hit);
  // Fuses the held sonar readings through `model`, dropping those the laser contradicts and
  // those of the transducers whose bit is set in `excluded`, and empties the hold.
  SonarGateCounts fuse(EvidenceGrid& grid, const SonarModel& model, std::uint16_t excluded = 0);
  // Whether the reading would pass (exposed for tests).
  bool passes(const hal::Pose2& sensor, double range_m, double half_cone_rad) const;
  int held() const { return count_; }
  // Hash of the held readings and laser returns of the sweep in progress.
  std::uint64_t state_hash() const;

 private:
  struct Reading {
    hal::Pose2 sensor;
    double range_m = 0.0;
    int transducer = -1;
  };
  int bin_of(double bearing_rad) const;

  SonarGateOptions options_;
  hal::Vec2 centre_;
  std::vector<Reading> held_;  // capacity fixed at construction
  int count_ = 0;
  std::array<float, kBins> nearest_{};  // nearest laser return per bearing bin, from the centre
};

}  // namespace magellan::controller::grid

// Sonar sensor model (paper 2.2.1; docs/recognition.md): the Moravec-Elfes cone. Cells well
// inside the cone before the range get free evidence, the arc at the range gets occupied
// evidence, both weighted by the angle off the beam axis and by range; a reading at max range
// (no echo, often a specular reflection) only clears the cone, and only up to a limit.
#pragma once

#include <array>

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::grid {

struct SonarModelOptions {
  // Log-odds added to an arc cell on the beam axis at zero range (fixed-point units, 100/nat).
  int occupied_log_odds = 60;
  // Log-odds added to a cell inside the cone on the axis at zero range (negative: free).
  int free_log_odds = -25;
  // Radial thickness of the occupied arc (the range tolerance). A cell whose radial extent is
  // larger still counts as on the arc when the arc crosses it, so the arc never has holes.
  double arc_thickness_m = 0.10;
  // Evidence falls linearly with range: the weight at the sonar's max range is
  // 1 - range_falloff (wide arcs far away say less about each cell).
  double range_falloff = 0.5;
  // A reading at max range (no echo) adds free evidence only up to this range: the echo may
  // have been reflected away (paper 2.2.1), so far cells stay as they are.
  double no_echo_free_range_m = 2.0;
  // Scale of the free evidence of a no-echo reading relative to a normal one (0..1].
  double no_echo_free_scale = 0.5;
};

// Limits of every field (base::OptionCheck).
void check(const SonarModelOptions& o, const base::OptionCheck& c);

class SonarModel {
 public:
  // The beam geometry (cone, min and max range) comes from the robot's sonar configuration.
  // Throws std::invalid_argument on invalid options.
  SonarModel(const SonarModelOptions& options, const hal::SonarConfig& sonar);

  const SonarModelOptions& options() const { return options_; }
  const hal::SonarConfig& sonar() const { return sonar_; }

  // Fuses one reading taken by a transducer at `sensor` (position and beam axis heading in the
  // grid frame). A range at or above the sonar's max range means no echo; shorter than its min
  // range reads as the min range. Returns the number of cells changed.
  int fuse(EvidenceGrid& grid, const hal::Pose2& sensor, double range_m) const;

 private:
  static constexpr int kAngleBins = 64;
  struct Reading;  // one reading's beam and evidence weights (sonar_model.cpp)

  // Adds the evidence of one reading to the cells of [cx0, cx1] x [cy0, cy1] whose centres
  // lie in its cone, then to its axis cell if no arc cell took the echo. Returns the number
  // of cells changed.
  int fuse_cone(EvidenceGrid& grid, const Reading& reading, int cx0, int cy0, int cx1,
                int cy1) const;

  SonarModelOptions options_;
  hal::SonarConfig sonar_;
  double half_cone_ = 0.0;
  double tan_half_cone_ = 0.0;
  // Angular weight 1 - (alpha / half cone)^2 (Moravec-Elfes), tabulated by tan(alpha) so the
  // per-cell work is a division and a lookup instead of an atan2.
  std::array<double, kAngleBins> angle_weight_{};
};

}  // namespace magellan::controller::grid

// Infrared proximity sensor model (paper 2.2.1; docs/recognition.md): a short, narrow beam. The
// Nomad 200's IR beam (about 5 deg, up to about 24 in) is narrower than a cell over its whole
// range, so the beam is its axis plus the cells its end arc touches: free evidence along the
// axis up to the reading, occupied evidence on the cells at the reading. A reading at max range
// means nothing was nearer, so the whole beam is free.
#pragma once

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::grid {

struct IrModelOptions {
  // Log-odds added to the cells at the reading (fixed-point units, 100/nat). IR ranges depend
  // on the surface's reflectance, so this is weaker than the laser's.
  int occupied_log_odds = 40;
  // Log-odds added to each cell along the beam before the reading (negative: free).
  int free_log_odds = -30;
  // Whether a reading at max range ("nothing nearer") clears the beam.
  bool clear_on_no_echo = true;
};

// Limits of every field (base::OptionCheck).
void check(const IrModelOptions& o, const base::OptionCheck& c);

class IrModel {
 public:
  // Beam width and max range come from the robot's IR configuration. Throws
  // std::invalid_argument on invalid options.
  IrModel(const IrModelOptions& options, const hal::IrConfig& ir);

  const IrModelOptions& options() const { return options_; }
  const hal::IrConfig& ir() const { return ir_; }

  // Fuses one reading taken at `sensor` (position and beam heading in the grid frame). Returns
  // the number of cells changed.
  int fuse(EvidenceGrid& grid, const hal::Pose2& sensor, double range_m) const;

 private:
  IrModelOptions options_;
  hal::IrConfig ir_;
};

}  // namespace magellan::controller::grid

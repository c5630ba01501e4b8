// One run of `magellan localize`: the robot starts at a known pose and drives random legs
// through the rooms (host/sim/route.hpp), crossing doorways and announcing each room change
// by name as navigation does when it traverses a gateway link, with continuous localization
// (paper 2.4) on or off; the pose error is sampled against the simulated truth every tick, in
// the active room's frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/sim/world.hpp"
#include "host/tick_observer.hpp"
#include "host/failsafe_tally.hpp"

namespace magellan::host::sim {

struct LocalizationRunOptions {
  std::string db;           // load the taught map from here when it holds one (else teach)
  std::string layout;       // furniture layout applied after teaching ("": as taught)
  bool localize = true;     // continuous localization (false: dead reckoning alone)
  bool adapt = false;       // map adaptation; the adapted room grids go back to db
  bool learn_scale = true;  // learn the encoders' translation scale
  double distance_m = 200.0;
  std::uint64_t seed = 1;
  ObserverFactory observe;  // watches every tick of the run, teaching included (--record)
  // Faults armed once the map is taught or loaded (docs/faults.md).
  std::vector<hal::sim::Fault> faults;
};

struct Sample {
  double distance_m;
  double trans_err_m;
  double heading_err_deg;  // estimate minus truth, signed
  int room;                // the controller's active room (index into its map)
  double scale;            // the encoders' translation scale in use
};

// One registration as the controller reported it.
struct RegistrationRow {
  double distance_m;
  const char* status;
  bool recovery;
  int score, margin;
  double agreement, occupied_fraction;
  int deficit_x, deficit_y;  // the profile's lead over slides along the room's x and y
  int turned_lead;           // ... and over the turned samples
  double correction_m;       // applied at the robot (0 when rejected)
  double error_m;            // the pose error against the truth just before
};

struct LocalizationRun {
  std::vector<Sample> samples;
  std::uint64_t accepted = 0, rejected = 0, goals_failed = 0;
  std::uint64_t recoveries = 0, recovered = 0, partial = 0, adapted_cells = 0, adapted_state_changes = 0;
  double translation_scale = 1.0;  // learned by continuous localization
  bool loaded = false;             // the map came from the database
  std::vector<std::string> rooms;  // the controller's room names, by index
  std::vector<RegistrationRow> registrations;
  double correction_mean_m = 0.0;
  double distance_m = 0.0;
  // Failsafes (docs/faults.md): the controller's events, and contacts the robot began with
  // anything (simulated truth) after the faults were armed.
  FailsafeTally failsafes;
  std::uint64_t collisions = 0;
  double end_error_m() const { return samples.empty() ? 0.0 : samples.back().trans_err_m; }
};

// Builds the simulator and the controller, teaches (or loads) the map, drives, and with
// adaptation on and a loaded map writes the adapted room grids back to the database.
LocalizationRun run_localization(const hal::sim::World& world, const LocalizationRunOptions& options);

}  // namespace magellan::host::sim

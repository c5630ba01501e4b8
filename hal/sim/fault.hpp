// Faults the simulator injects into what the robot reports (docs/faults.md): sensors dead,
// stuck or noisy, the laser dropping out, the turret stalled, the encoders slipping in bursts,
// a bumper stuck pressed, frames late, repeated, missing or garbled. A fault is given on the
// command line (`--fault KIND:key=value,...`) or in a world file (`[[fault]]`, docs/worlds.md),
// both with the same keys. Times count from the moment the host arms the faults (after the
// map is taught or loaded), so teaching is never faulted.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace magellan::hal::sim {

enum class FaultKind : std::uint8_t {
  kSonarDead,      // transducer `sensor` hears no echo (reads max range)
  kSonarStuck,     // transducer `sensor` reads `range` whatever is there
  kSonarNoisy,     // transducer `sensor` gets extra Gaussian noise of `sigma`
  kIrStuck,        // IR `sensor` reads `range`
  kLaserDropout,   // whole scans lost (no scan in the frame) with `probability` each period
  kLaserSector,    // rays between `from` and `to` degrees of the arc return nothing
  kTurretStall,    // the turret does not turn, whatever it is commanded
  kEncoderSlip,    // every `every` s, for `burst` s, the wheels slip: true travel is (1 - slip)
                   // of what the encoders count
  kBumperStuck,    // bumper segment `sensor` reads pressed
  kFrameLate,      // frames arrive `delay` s after they were taken (timestamps lag)
  kFrameRepeat,    // with `probability` each period, the previous frame again (same timestamp)
  kFrameMissing,   // with `probability` each period, `frames` frames are lost: the backend runs
                   // that many periods on the last command before the next frame
  kFrameGarbage,   // with `probability` each period, one reading is NaN, infinite, negative or
                   // absurdly large, or an encoder is NaN or infinite
};

struct Fault {
  FaultKind kind = FaultKind::kSonarDead;
  double start_s = 0.0;     // after arming
  double duration_s = 0.0;  // 0: until the end of the run
  int sensor = 0;           // sonar or IR index, bumper segment
  double range_m = 1.0;     // stuck range
  double sigma_m = 0.5;     // extra noise
  double probability = 1.0;
  double from_deg = -5.0;   // laser sector, degrees from the arc's centre ray
  double to_deg = 0.0;
  double every_s = 10.0;    // encoder slip bursts
  double burst_s = 2.0;
  double slip = 0.3;
  double delay_s = 0.5;     // late frames
  int frames = 5;           // frames lost at once
};

// A fault's name on the command line and in world files ("sonar-stuck").
const char* to_string(FaultKind k);
// Every kind with the keys it takes, one line each, for help texts and docs.
std::vector<std::string> fault_usage();

// A key and its value as read from a spec or a [[fault]] table.
struct FaultParam {
  std::string key;
  double value = 0.0;
};
// A fault of kind `kind` (its name) with these parameters; throws std::invalid_argument
// naming the key and its range when a key is unknown for the kind, missing or out of range.
Fault make_fault(std::string_view kind, const std::vector<FaultParam>& params);
// Parses "KIND" or "KIND:key=value,key=value"; throws std::invalid_argument.
Fault parse_fault_spec(std::string_view spec);
// The fault as a spec that parses back to it (for reports).
std::string describe(const Fault& f);

}  // namespace magellan::hal::sim

// Judges, from the frames alone, which sensors are faulty (docs/faults.md), and keeps the
// SensorMask that fusion leaves out. Each channel (a sonar transducer, an IR sensor, a laser
// ray) is watched for two faults:
//  - stuck: the same reading (within stuck_tolerance_m), stuck_readings times in a row, while
//    the turret turned through stuck_turn_rad -- a working sensor sees other things then (a
//    reading at the minimum range, something touching the robot, is no evidence either way);
//  - blank (sonar and laser): no return, blank_readings times in a row, while the turret turned
//    nearly all round (blank_turn_rad) and the other sonars and laser rays returned blank_peer_returns
//    ranges it could have seen -- surfaces were there in every direction it looked.
// The turn is the span of the turret's unwrapped encoder heading over the run (a jump
// faster than the turret turns is an encoder definition and left out), so jitter does not add
// up to a turn. A channel is used again at its first reading that breaks the pattern.
// A bumper segment pressed over stuck_bumper_m of travel is stuck (a real contact stops the
// wheels, and backing off frees it) and is left out of motion until it is released; a laser
// that delivers no scan for silent_ticks (from the start or since its last scan) is reported
// silent; a turret commanded
// at stall_rate_radps or more that does not move for stall_ticks is reported stuck (a sweep
// fails on its own check, SweepOptions). Every change is one
// event per kind and tick (SensorExcluded, SensorRestored). Fixed memory.
#pragma once

#include <array>
#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/core/messages.hpp"
#include "controller/grid/sensor_mask.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::core {

struct SensorHealthOptions {
  bool enabled = true;
  int stuck_readings = 10;
  double stuck_tolerance_m = 0.001;      // under half the Nomad's 0.1 in range step
  double stuck_turn_rad = 1.5707963;     // a quarter turn
  int blank_readings = 20;
  // Nearly a whole turn (315 deg): a sweep's laser sets span 350 deg and its return the rest.
  double blank_turn_rad = 5.4977871;
  int blank_peer_returns = 30;
  double stuck_bumper_m = 0.5;           // more than two back-offs (0.2 m each)
  int silent_ticks = 20;                 // 2 s at 10 Hz
  int stall_ticks = 10;                  // as SweepOptions
  double stall_rate_radps = 0.05;
  double stall_motion_rad = 0.0005;
};

// Limits of every field (base::OptionCheck).
void check(const SensorHealthOptions& o, const base::OptionCheck& c);

class SensorHealth {
 public:
  using Emit = void (*)(void* owner, Severity severity, const EventBody& body);

  SensorHealth(const SensorHealthOptions& options, const hal::RobotConfig& robot);

  // Watches one used frame, the odometry distance travelled when it came and the turret rate
  // commanded in the period before it; emits the changes through emit.
  void observe(const hal::SensorFrame& f, double distance_m, double turret_commanded_radps, Emit emit,
               void* owner);
  // What fusion leaves out.
  const grid::SensorMask& mask() const { return mask_; }
  // Bumper segments left out of motion.
  std::uint32_t bumpers_out() const { return bumpers_out_; }
  bool laser_silent() const { return silent_; }
  bool turret_stalled() const { return turret_stalled_; }
  int laser_rays_out() const { return static_cast<int>(mask_.laser.count()); }
  std::uint64_t state_hash() const;

 private:
  enum class Kind : std::uint8_t { kSonar, kIr, kLaser };
  struct Channel {
    float ref_m = -1.0f;     // the reading of the current run of equal ones
    int same = 0;            // its length
    double same_lo = 0.0, same_hi = 0.0;    // span of the turret heading over it
    int blank = 0;           // no-return readings in a row
    double blank_lo = 0.0, blank_hi = 0.0;  // span of the turret heading over them
    std::uint64_t peers_at = 0;  // peer returns counter when the blank run began
    bool out = false;
    SensorFault why = SensorFault::kStuck;
  };
  // One tick's changes of a kind, reported as one event each way.
  struct Changes {
    int first_out = -1, last_out = -1, first_in = -1, last_in = -1;
    SensorFault why = SensorFault::kStuck;
  };

  void count_returns(const hal::SensorFrame& f);
  // Returns +1 when the channel was just excluded, -1 when just restored, else 0.
  int watch(Channel& c, double range_m, double min_range_m, double max_range_m, bool blank_test,
            std::uint64_t peers);
  void note(Changes& ch, int index, int change, SensorFault why) const;
  void report(SensorKind kind, const Changes& ch, Emit emit, void* owner) const;
  void watch_bumpers(std::uint32_t bumpers, double distance_m, Emit emit, void* owner);
  void watch_laser_scans(const hal::SensorFrame& f, Emit emit, void* owner);
  void watch_turret(double step_rad, double commanded_radps, Emit emit, void* owner);

  SensorHealthOptions options_;
  hal::RobotConfig robot_;
  std::array<Channel, hal::kSonarCount> sonar_{};
  std::array<Channel, hal::kIrCount> ir_{};
  std::array<Channel, hal::kMaxLaserRays> laser_{};
  int laser_used_ = 0;  // laser channels a frame has reached (the rest are as constructed)
  grid::SensorMask mask_;
  bool started_ = false;
  double turret_prev_ = 0.0;
  double heading_ = 0.0;          // unwrapped turret heading
  std::uint64_t seen_sonar_ = 0;  // returns any sonar or laser ray could have given a sonar
  std::uint64_t seen_laser_ = 0;  // ... a laser ray
  std::array<double, 32> pressed_at_m_{};  // odometry distance when each segment was pressed
  std::uint32_t pressed_ = 0;
  std::uint32_t bumpers_out_ = 0;
  int ticks_without_scan_ = 0;
  bool silent_ = false;
  int turret_unmoved_ = 0;
  bool turret_stalled_ = false;
};

}  // namespace magellan::controller::core

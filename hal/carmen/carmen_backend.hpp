// A CARMEN log played as a robot (hal::RobotBackend): one SensorFrame per control period, the
// log's scans at their time in it, odometry from the corrected poses' increments with an
// optional error (hal/carmen/odometry_noise.hpp), the corrected pose kept beside as the truth
// (never in a frame). The robot goes where the log went, whatever is commanded; only encoder
// redefinitions (continuous localization's corrections) take effect.
//
// Time: scan i is played schedule[i] periods after the first (scan_schedule). Between scans
// the truth moves linearly from one corrected pose to the next. No sonar, no IR; the laser is
// fixed to the base, so the turret encoder turns with the steering.
#pragma once

#include <cstdint>
#include <vector>

#include "hal/carmen/carmen_log.hpp"
#include "hal/carmen/odometry_noise.hpp"
#include "hal/rng.hpp"
#include "hal/robot_backend.hpp"

namespace magellan::hal::carmen {

struct CarmenBackendOptions {
  OdometryNoise noise;     // encoder error (none: the corrected increments exactly)
  std::uint64_t seed = 1;  // of the noise
  // When the log's scan timestamps do not increase (corrected logs that print them with six
  // digits, as MIT CSAIL's), scans are spaced by the time the robot needs to move between them
  // at this speed and turn rate.
  double pace_mps = 0.5;
  double pace_radps = 1.0;
};

// Limits of every field (the noise's, the paces positive); throws std::invalid_argument.
void check(const CarmenBackendOptions& o);

// The period of each scan after the first: from the timestamps when they increase throughout
// the log, else paced from the motion; at least one period apart (one scan per frame).
std::vector<std::uint64_t> scan_schedule(const CarmenLog& log, std::uint64_t period_us,
                                         const CarmenBackendOptions& options);
// Whether the log's scan timestamps increase from each scan to the next.
bool timestamps_usable(const CarmenLog& log);

class CarmenBackend : public RobotBackend {
 public:
  // Plays `log` (borrowed, must outlive the backend) from scan first_scan, its encoders at
  // zero and its clock at start_us (a host replaying stretches keeps its clock going on).
  CarmenBackend(const CarmenLog& log, const RobotConfig& robot, const CarmenBackendOptions& options,
                std::size_t first_scan = 0, std::uint64_t start_us = 0);

  const RobotConfig& config() const override { return robot_; }
  const SensorFrame& read() const override { return frame_; }
  void write(const CommandFrame& command) override { command_ = command; }
  void advance() override;
  std::uint64_t now_us() const override { return now_us_; }

  // The truth, never given to the controller: the robot's corrected pose now (log frame).
  const Pose2& truth() const { return truth_; }
  // The scan the current frame carries, or -1.
  int scan() const { return scan_; }
  // The last scan of the log has been played.
  bool finished() const { return next_ >= log_.scans.size() && scan_ < 0; }
  double distance_m() const { return distance_m_; }  // true path length so far
  const std::vector<std::uint64_t>& schedule() const { return schedule_; }

 private:
  Pose2 truth_at(std::uint64_t period) const;
  void sense();

  const CarmenLog& log_;
  RobotConfig robot_;
  CarmenBackendOptions options_;
  std::vector<std::uint64_t> schedule_;
  Rng rng_;
  std::uint64_t start_ = 0;   // schedule period of the first scan played
  std::uint64_t period_ = 0;  // periods since the start
  std::uint64_t now_us_ = 0;
  std::size_t next_ = 0;      // next scan to play
  std::size_t segment_ = 0;   // truth between scans segment_ and segment_ + 1
  int scan_ = -1;
  std::uint32_t sequence_ = 0;
  Pose2 truth_;
  Pose2 encoder_;             // x, y and the steering heading
  double turret_offset_ = 0.0;  // turret encoder minus steering encoder
  double distance_m_ = 0.0;
  CommandFrame command_;
  SensorFrame frame_;
};

}  // namespace magellan::hal::carmen

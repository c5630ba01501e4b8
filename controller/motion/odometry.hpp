// Odometry as the controller sees it: the encoder frame is the pose estimate, because
// continuous localization corrects by redefining the encoders (paper 2.4). This tracks the
// pose, the distance travelled and the encoder redefinitions in flight.
#pragma once

#include <cstdint>

#include "hal/frames.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::motion {

struct OdometryState {
  hal::Pose2 pose;              // x, y and the steering heading, encoder (= room) frame
  double turret_rad = 0.0;      // turret heading, same frame, wrapped to [-pi, pi)
  double distance_m = 0.0;      // path length travelled since start
  double speed_mps = 0.0;       // from the last two frames
  std::uint64_t timestamp_us = 0;
};

class Odometry {
 public:
  // Takes a frame. A jump caused by a redefinition we requested is not counted as travel.
  void update(const hal::SensorFrame& f);
  // Record that the next frame carries an encoder redefinition to this pose.
  void expect_definition(const hal::Pose2& pose, double turret_rad);
  // Factor on the encoders' translation (the wheels' true circumference over the nominal
  // one, as continuous localization learns it). 1: the pose is the encoders' pose; otherwise
  // each period's encoder displacement is scaled, and the pose and the encoders differ by an
  // offset until the next definition sets the encoders to the pose again.
  void set_translation_scale(double s) { scale_ = s; }
  double translation_scale() const { return scale_; }
  const OdometryState& state() const { return state_; }
  bool started() const { return started_; }
  std::uint64_t state_hash() const;

 private:
  OdometryState state_;
  hal::Vec2 encoder_;  // the encoders' position in the last frame
  double scale_ = 1.0;
  bool started_ = false;
  bool definition_pending_ = false;
};

}  // namespace magellan::controller::motion

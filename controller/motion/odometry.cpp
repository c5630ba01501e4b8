#include "controller/motion/odometry.hpp"

#include <cmath>

#include "hal/rng.hpp"

namespace magellan::controller::motion {

void Odometry::update(const hal::SensorFrame& f) {
  const hal::Vec2 e{f.encoder_x_m, f.encoder_y_m};
  hal::Pose2 p{e.x, e.y, hal::wrap_angle(f.encoder_steering_rad)};
  const double turret = hal::wrap_angle(f.encoder_turret_rad);
  if (started_ && !definition_pending_) {
    if (scale_ != 1.0) {
      // The heading is the encoders'; the position moves by the scaled displacement.
      p.x = state_.pose.x + scale_ * (e.x - encoder_.x);
      p.y = state_.pose.y + scale_ * (e.y - encoder_.y);
    }
    const double step = std::hypot(p.x - state_.pose.x, p.y - state_.pose.y);
    state_.distance_m += step;
    const double dt = static_cast<double>(f.timestamp_us - state_.timestamp_us) * 1e-6;
    state_.speed_mps = dt > 0 ? step / dt : 0.0;
  }
  definition_pending_ = false;
  started_ = true;
  encoder_ = e;
  state_.pose = p;
  state_.turret_rad = turret;
  state_.timestamp_us = f.timestamp_us;
}

void Odometry::expect_definition(const hal::Pose2& pose, double turret_rad) {
  definition_pending_ = true;
  // Until the frame arrives, act on the pose we asked for.
  state_.pose = pose;
  state_.turret_rad = hal::wrap_angle(turret_rad);
}

}  // namespace magellan::controller::motion

namespace magellan::controller::motion {

std::uint64_t Odometry::state_hash() const {
  hal::Fnv1a h;
  h.add(state_.pose);
  h.add(state_.turret_rad);
  h.add(state_.distance_m);
  h.add(state_.speed_mps);
  h.add(state_.timestamp_us);
  h.add(encoder_);
  h.add(scale_);
  h.add(started_);
  h.add(definition_pending_);
  return h.value();
}

}  // namespace magellan::controller::motion

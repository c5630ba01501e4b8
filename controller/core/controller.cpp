#include "controller/core/controller.hpp"

#include "hal/rng.hpp"

namespace magellan::controller::core {

namespace {
const ControllerOptions& validated(const ControllerOptions& o) {
  o.validate();
  return o;
}
}  // namespace

Controller::Controller(const hal::RobotConfig& robot, const ControllerOptions& options)
    : robot_(robot),
      opt_(validated(options)),
      inbox_(static_cast<std::size_t>(options.inbox_capacity)),
      outbox_(static_cast<std::size_t>(options.outbox_capacity)),
      motion_(options.motion, robot.base) {}

bool Controller::submit(const Command& command) { return inbox_.push(command); }

bool Controller::poll(Event& out) { return outbox_.pop(out); }

void Controller::emit(EventType type, std::uint32_t command_id, const hal::Pose2& pose,
                      double value) {
  Event e;
  e.type = type;
  e.timestamp_us = snap_.timestamp_us;
  e.command_id = command_id;
  e.pose = pose;
  e.value = value;
  if (!outbox_.push(e)) ++snap_.events_dropped;
}

void Controller::handle(const Command& c, hal::CommandFrame& out) {
  switch (c.type) {
    case CommandType::kGoToPose:
      goal_command_id_ = c.id;
      motion_.start(c.pose, c.use_heading, snap_.timestamp_us);
      break;
    case CommandType::kStop:
      motion_.stop();
      break;
    case CommandType::kSetPose: {
      // The encoder frame is the pose estimate: redefine the encoders (paper 2.4). The turret
      // keeps its angle relative to the base.
      const OdometryState& o = odometry_.state();
      const double turret = c.pose.theta + hal::wrap_angle(o.turret_rad - o.pose.theta);
      out.define_position = true;
      out.define_x_m = c.pose.x;
      out.define_y_m = c.pose.y;
      out.define_angle = true;
      out.define_steering_rad = hal::wrap_angle_positive(c.pose.theta);
      out.define_turret_rad = hal::wrap_angle_positive(turret);
      odometry_.expect_definition(c.pose, turret);
      emit(EventType::kPoseDefined, c.id, c.pose);
      break;
    }
  }
}

hal::CommandFrame Controller::tick(const hal::SensorFrame& frame) {
  hal::CommandFrame out;
  out.timestamp_us = frame.timestamp_us;
  snap_.timestamp_us = frame.timestamp_us;
  ++snap_.ticks;
  odometry_.update(frame);

  Command c;
  while (inbox_.pop(c)) handle(c, out);

  MotionOutcome outcome = MotionOutcome::kNone;
  const Velocities v = motion_.step(odometry_.state(), frame.bumpers, &outcome);
  out.translation_mps = v.translation_mps;
  out.steering_radps = v.steering_radps;
  out.turret_radps = v.turret_radps;
  switch (outcome) {
    case MotionOutcome::kNone: break;
    case MotionOutcome::kReached:
      emit(EventType::kGoalReached, goal_command_id_, odometry_.state().pose);
      break;
    case MotionOutcome::kTimedOut:
    case MotionOutcome::kBlocked:
      emit(EventType::kGoalFailed, goal_command_id_, odometry_.state().pose,
           outcome == MotionOutcome::kBlocked ? 1.0 : 0.0);
      break;
    case MotionOutcome::kBumped:
      ++snap_.bumps;
      emit(EventType::kBumped, goal_command_id_, odometry_.state().pose);
      break;
  }

  snap_.odometry = odometry_.state();
  snap_.motion = motion_.mode();
  snap_.goal = motion_.goal();
  return out;
}

std::uint64_t Controller::state_hash() const {
  hal::Fnv1a h;
  const OdometryState& o = snap_.odometry;
  h.add(o.pose.x);
  h.add(o.pose.y);
  h.add(o.pose.theta);
  h.add(o.turret_rad);
  h.add(o.distance_m);
  h.add(snap_.ticks);
  h.add(static_cast<int>(snap_.motion));
  h.add(snap_.goal.x);
  h.add(snap_.goal.y);
  h.add(snap_.goal.theta);
  h.add(motion_.bumps());
  h.add(inbox_.size());
  h.add(outbox_.size());
  return h.value();
}

}  // namespace magellan::controller::core

#include "controller/navigation/reactive_driver.hpp"

#include "hal/rng.hpp"

namespace magellan::controller::navigation {

void check(const NavigationOptions& o, const base::OptionCheck& c) {
  c.nested("network", o.network);
  c.nested("candidates", o.candidates);
  c.nested("obstacles", o.obstacles);
  c.nested("avoid", o.avoid);
  c.nested("move", o.move);
  c.nested("centering", o.centering);
  c.nested("people", o.people);
  c.nested("escape", o.escape);
  c.nested("arbiter", o.arbiter);
}

ReactiveDriver::ReactiveDriver(const NavigationOptions& o, const hal::RobotConfig& robot)
    : candidates_(o.candidates),
      memory_(o.obstacles, robot),
      avoid_(o.avoid),
      move_(o.move),
      centering_(o.centering),
      people_(o.people),
      escape_(o.escape),
      arbiter_(o.arbiter) {}

void ReactiveDriver::sense(const hal::SensorFrame& f, const hal::Pose2& pose, double turret_rad) {
  memory_.expire(f.timestamp_us);
  memory_.add(f, pose, turret_rad);
}

void ReactiveDriver::reset() {
  escape_.reset();
  people_.reset();
}

DriveReport ReactiveDriver::drive(DriveContext ctx) {
  ctx.obstacles = &memory_;
  ctx.speed_mps = last_speed_mps_;
  DriveReport r;
  avoid_.vote(ctx, candidates_, &avoid_votes_, &vetoes_, &clearances_);
  move_.vote(ctx, candidates_, &move_votes_);
  r.centering = centering_.vote(ctx, candidates_, &centering_votes_);
  r.people = people_.vote(ctx, candidates_, &people_votes_);
  if (r.people) escape_.hold(ctx.now_us);
  r.escaping = escape_.vote(ctx, candidates_, &escape_votes_);
  const ArbiterOptions& w = arbiter_.options();
  const BehaviourVotes b[] = {
      {&avoid_votes_, w.avoid_weight},
      {&move_votes_, w.move_weight},
      {r.centering ? &centering_votes_ : nullptr, w.centering_weight},
      {r.people ? &people_votes_ : nullptr, w.people_weight},
      {r.escaping ? &escape_votes_ : nullptr, w.escape_weight},
  };
  r.decision = arbiter_.decide(candidates_, b, 5, vetoes_, clearances_, avoid_);
  last_speed_mps_ = r.decision.translation_mps;
  return r;
}

std::uint64_t ReactiveDriver::state_hash() const {
  hal::Fnv1a h;
  h.add(memory_.state_hash());
  h.add(people_.state_hash());
  h.add(escape_.state_hash());
  h.add(last_speed_mps_);
  return h.value();
}

}  // namespace magellan::controller::navigation

// Controller::state_hash: everything that determines what the controller does next, so that
// two controllers with equal hashes behave the same on the same input (replay compares it
// tick by tick). A field left out here is a divergence replay cannot see.
#include "controller/core/controller.hpp"
#include "hal/rng.hpp"

namespace magellan::controller::core {

namespace {

void add(hal::Fnv1a& h, const Name& n) {
  h.add(n.view().size());
  h.add_bytes(n.c_str(), n.view().size());
  h.add(n.truncated());
}

void add(hal::Fnv1a& h, const Stretch& s) {
  h.add(s.scans);
  h.add(s.centre);
}

// Commands field by field (never their padding).
void add(hal::Fnv1a& h, const Command& c) {
  h.add(c.id);
  h.add(c.type());
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, GoToPose>) {
          h.add(m.pose);
          h.add(m.use_heading);
        } else if constexpr (std::is_same_v<T, SetPose>) {
          h.add(m.pose);
          add(h, m.room);
        } else if constexpr (std::is_same_v<T, SetRoom>) {
          add(h, m.room);
        } else if constexpr (std::is_same_v<T, AddRoomViewpoint>) {
          add(h, m.room);
          add(h, m.stretch);
        } else if constexpr (std::is_same_v<T, TeachPlace>) {
          add(h, m.place);
          add(h, m.room);
          add(h, m.stretch);
        } else if constexpr (std::is_same_v<T, Recognize>) {
          h.add(m.use_heading_prior);
          h.add(m.heading_prior_rad);
          h.add(m.apply);
          h.add(m.use_pose_prior);
          h.add(m.prior_sigma_m);
          add(h, m.stretch);
        } else if constexpr (std::is_same_v<T, SetRoomTransform>) {
          add(h, m.from);
          add(h, m.to);
          h.add(m.from_to);
        } else if constexpr (std::is_same_v<T, AddLink>) {
          add(h, m.from);
          add(h, m.to);
          h.add(m.confidence);
        } else if constexpr (std::is_same_v<T, NavigateTo>) {
          add(h, m.place);
        }
      },
      c.body);
}

}  // namespace

std::uint64_t Controller::state_hash() const {
  hal::Fnv1a h;
  // Time, pose and odometry.
  h.add(snap_.ticks);
  h.add(snap_.timestamp_us);
  h.add(odometry_.state_hash());
  h.add(snap_.active_room.value);
  h.add(last_correction_.distance);
  h.add(last_correction_.position);
  // The executive: what it is doing and for which command.
  h.add(snap_.activity);
  h.add(motion_.state_hash());
  h.add(goal_command_id_);
  h.add(sweep_.state_hash());
  h.add(still_.state_hash());
  h.add(sweep_purpose_);
  h.add(sweep_target_.value);
  h.add(sweep_frame_);
  h.add(sweep_laser_rays_);
  add(h, sweep_command_);
  h.add(sonar_gate_.state_hash());
  h.add(stretch_.state_hash());
  h.add(recognizer_.state_hash());
  h.add(similarity_.state_hash());
  h.add(pending_apply_);
  h.add(applied_pose_);
  // Navigation: the executive's state, the network's clocks and the reactive driver.
  h.add(nav_.phase);
  h.add(nav_.command_id);
  h.add(nav_.goal.value);
  h.add(nav_.current.value);
  h.add(nav_.route.count);
  for (int i = 0; i < nav_.route.count; ++i) h.add(nav_.route.links[i].value);
  h.add(nav_.route_index);
  h.add(nav_.replans);
  h.add(nav_.links_done);
  h.add(nav_.failures);
  h.add(nav_.link.value);
  h.add(nav_.target.value);
  h.add(nav_.switch_pending);
  h.add(nav_.from);
  h.add(nav_.to);
  h.add(nav_.leg_started_us);
  for (const ProgressWatch* w : {&nav_.progress, &nav_.near}) {
    h.add(w->best_m);
    h.add(w->since_us);
  }
  h.add(nav_.approaching);
  h.add(nav_.approaches);
  h.add(nav_.registered);
  h.add(nav_.registered_at_m);
  h.add(nav_.awaiting);
  h.add(nav_.with_prior);
  h.add(nav_.attempts);
  h.add(nav_.candidate_count);
  h.add(nav_.rejections_in_row);
  h.add(nav_.hypothesis);
  h.add(nav_.hypothesis_room.value);
  h.add(nav_.hypothesis_pose);
  for (int i = 0; i < nav_.candidate_count; ++i) {
    const recognition::Candidate& c = nav_.candidates[static_cast<std::size_t>(i)];
    h.add(c.place.value);
    h.add(c.room.value);
    h.add(c.pose_in_room);
    h.add(nav_.origins[static_cast<std::size_t>(i)].value);
  }
  h.add(nav_.candidates_at);
  h.add(recognition_finished_);
  h.add(network_.state_hash());
  h.add(driver_.state_hash());
  // What it knows: the map, the grid being built, continuous localization.
  h.add(map_.state_hash());
  h.add(scratch_grid_.state_hash());
  h.add(localizer_.state_hash());
  // The failsafes on the input: what the guard and the sensor health judged, what is held.
  h.add(guard_.state_hash());
  h.add(health_.state_hash());
  h.add(held_.translation_mps);
  h.add(held_.steering_radps);
  h.add(held_.turret_radps);
  h.add(last_verdict_);
  h.add(snap_.input_stale);
  h.add(stale_age_us_);
  // What is waiting: the commands queued for the next tick, the events not yet drained.
  h.add(inbox_.size());
  for (std::size_t i = 0; i < inbox_.size(); ++i) add(h, inbox_[i]);
  h.add(outbox_.size());
  return h.value();
}

}  // namespace magellan::controller::core

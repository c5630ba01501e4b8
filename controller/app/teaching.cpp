#include "controller/app/teaching.hpp"

#include <stdexcept>

namespace magellan::app {

using controller::core::Command;
using controller::core::CommandType;
using controller::core::Event;
using controller::core::EventType;
using controller::core::Name;

bool run_until(Host& host, const std::function<bool()>& pred, int max_ticks,
               const Host::EventSink& sink) {
  for (int t = 0; t < max_ticks; ++t) {
    if (pred()) return true;
    host.step(sink);
  }
  return pred();
}

void put_down(sim::Simulator& sim, const hal::Pose2& p) {
  const double turret_on_base = hal::wrap_angle(sim.truth().turret_rad - sim.truth().pose.theta);
  sim.place_robot(p, hal::wrap_angle(p.theta + turret_on_base));
}

hal::Pose2 to_room_frame(const sim::World& world, const std::string& room, const hal::Pose2& p) {
  const sim::Room* r = world.find_room(room);
  if (!r) throw std::runtime_error("unknown room '" + room + "'");
  return r->frame.inverse() * p;
}

namespace {

// Puts the robot down at a world pose, tells the controller the pose in the room frame, and
// runs one sweep command; returns the simulated seconds the sweep took.
double sweep_at(sim::Simulator& sim, controller::core::Controller& ctl, Host& host,
                const std::string& room, const hal::Pose2& world_pose, Command sweep,
                EventType done_event, const Host::EventSink& on_event) {
  put_down(sim, world_pose);
  Command set;
  set.type = CommandType::kSetPose;
  set.pose = to_room_frame(sim.world(), room, world_pose);
  set.name = Name(room);
  ctl.submit(set);
  ctl.submit(sweep);
  bool done = false;
  std::string failure;
  const std::uint64_t t0 = sim.now_us();
  run_until(host, [&] { return done || !failure.empty(); }, 20000, [&](const Event& e) {
    if (e.type == done_event) done = true;
    if (e.type == EventType::kSweepFailed) failure = "the sweep did not complete";
    if (e.type == EventType::kCommandRejected) failure = std::string(e.name.view());
    if (on_event) on_event(e);
  });
  if (!done)
    throw std::runtime_error("teaching in room '" + room + "' failed: " +
                             (failure.empty() ? "no answer from the controller" : failure));
  return static_cast<double>(sim.now_us() - t0) * 1e-6;
}

}  // namespace

TeachReport teach_world(sim::Simulator& sim, controller::core::Controller& ctl, Host& host,
                        const std::function<void(int, int)>& progress,
                        const Host::EventSink& on_event) {
  const sim::World& w = sim.world();
  TeachReport rep;
  const std::uint64_t start_us = sim.now_us();
  const int total = static_cast<int>(w.viewpoints.size() + w.places.size());
  int done = 0;
  double sweep_s = 0.0;

  for (const sim::Viewpoint& vp : w.viewpoints) {
    Command c;
    c.type = CommandType::kAddRoomViewpoint;
    c.name = Name(vp.room);
    sweep_s += sweep_at(sim, ctl, host, vp.room, vp.pose, c, EventType::kViewpointAdded, on_event);
    rep.sonar_readings += ctl.snapshot().sweep_sonar_readings;
    rep.sonar_dropped += ctl.snapshot().sweep_sonar_dropped;
    ++rep.viewpoints;
    if (progress) progress(++done, total);
  }
  for (const sim::Place& p : w.places) {
    Command c;
    c.type = CommandType::kTeachPlace;
    c.name = Name(p.name);
    c.room = Name(p.room);
    sweep_s += sweep_at(sim, ctl, host, p.room, p.pose, c, EventType::kPlaceTaught, on_event);
    rep.sonar_readings += ctl.snapshot().sweep_sonar_readings;
    rep.sonar_dropped += ctl.snapshot().sweep_sonar_dropped;
    ++rep.places;
    if (progress) progress(++done, total);
  }

  controller::core::WorldMap& map = ctl.map();
  const char* why = nullptr;
  // Rooms joined by a link (through a gateway) get the transform between their frames, as
  // the operator measured it.
  auto adjacent = [&](const std::string& ra, const std::string& rb) {
    for (const sim::Link& l : w.links) {
      const std::string& fa = w.find_place(l.from)->room;
      const std::string& fb = w.find_place(l.to)->room;
      if ((fa == ra && fb == rb) || (fa == rb && fb == ra)) return true;
    }
    return false;
  };
  for (std::size_t a = 0; a < w.rooms.size(); ++a)
    for (std::size_t b = a + 1; b < w.rooms.size(); ++b) {
      const int ia = map.find_room(w.rooms[a].name), ib = map.find_room(w.rooms[b].name);
      if (ia < 0 || ib < 0 || !adjacent(w.rooms[a].name, w.rooms[b].name)) continue;
      const hal::Pose2 a_to_b = w.rooms[b].frame.inverse() * w.rooms[a].frame;
      if (!map.set_room_transform(ia, ib, a_to_b, &why)) throw std::runtime_error(why);
      ++rep.transforms;
    }
  for (const sim::Link& l : w.links) {
    const int from = map.find_place(l.from), to = map.find_place(l.to);
    if (map.add_link(from, to, l.confidence, &why) < 0) throw std::runtime_error(why);
    ++rep.links;
    if (l.bidirectional) {
      if (map.add_link(to, from, l.confidence, &why) < 0) throw std::runtime_error(why);
      ++rep.links;
    }
  }
  rep.rooms = map.room_count();
  rep.sweep_seconds_mean = total > 0 ? sweep_s / total : 0.0;
  rep.simulated_seconds = static_cast<double>(sim.now_us() - start_us) * 1e-6;
  return rep;
}

}  // namespace magellan::app

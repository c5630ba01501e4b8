#include "host/sim/teaching.hpp"

#include <algorithm>
#include <stdexcept>

#include "host/report.hpp"

namespace magellan::host::sim {

static_assert(hal::sim::kMaxNameLength == controller::base::Name::kMaxLength,
              "world files must refuse the room and place names the controller cannot hold");

namespace command = controller::core::command;
using controller::core::Command;
using controller::core::CommandRejected;
using controller::core::Event;
using controller::core::EventType;

controller::core::ControllerOptions options_for(const hal::sim::World& w,
                                                controller::core::ControllerOptions o) {
  const int rooms = static_cast<int>(w.rooms.size());
  const int places = static_cast<int>(w.places.size());
  const int links = static_cast<int>(w.links.size());
  o.max_rooms = std::max(o.max_rooms, rooms + 2);
  o.max_places = std::max(o.max_places, places + 8);
  o.max_links = std::max(o.max_links, 2 * links + 32);
  // Teaching submits every transform and link at once.
  o.inbox_capacity = std::max(o.inbox_capacity, rooms * (rooms - 1) / 2 + 2 * links + 8);
  return o;
}

MapExpectation expectation_of(const hal::sim::World& w) {
  MapExpectation e{w.name, {}};
  for (const hal::sim::Place& p : w.places) e.places.push_back(p.name);
  return e;
}

void put_down(hal::sim::Simulator& sim, const hal::Pose2& p) {
  const double turret_on_base = hal::wrap_angle(sim.truth().turret_rad - sim.truth().pose.theta);
  sim.place_robot(p, hal::wrap_angle(p.theta + turret_on_base));
}

hal::Pose2 to_room_frame(const hal::sim::World& world, const std::string& room, const hal::Pose2& p) {
  const hal::sim::Room* r = world.find_room(room);
  if (!r) throw std::runtime_error("unknown room '" + room + "'");
  return r->frame.inverse() * p;
}

namespace {

std::string refusal(const Event& e) {
  const auto* r = e.get<CommandRejected>();
  return std::string(to_string(r->command)) + " refused: " + to_string(r->reason);
}

// Puts the robot down at a world pose, tells the controller the pose in the room frame, and
// runs one sweep command; returns the simulated seconds the sweep took.
double sweep_at(hal::sim::Simulator& sim, RunLoop& loop, const std::string& room,
                const hal::Pose2& world_pose, const Command& sweep, EventType done_event,
                const RunLoop::EventSink& on_event) {
  put_down(sim, world_pose);
  controller::core::Controller& ctl = loop.controller();
  ctl.submit(command::set_pose(to_room_frame(sim.world(), room, world_pose), room));
  ctl.submit(sweep);
  bool done = false;
  std::string failure;
  const std::uint64_t t0 = sim.now_us();
  loop.run_until([&] { return done || !failure.empty(); }, 20000, [&](const Event& e) {
    if (e.type() == done_event) done = true;
    if (e.type() == EventType::kSweepFailed) failure = "the sweep did not complete";
    if (e.type() == EventType::kCommandRejected) failure = refusal(e);
    if (on_event) on_event(e);
  });
  if (!done)
    throw std::runtime_error("teaching in room '" + room + "' failed: " +
                             (failure.empty() ? "no answer from the controller" : failure));
  return static_cast<double>(sim.now_us() - t0) * 1e-6;
}

// Rooms joined by a link (through a gateway) get the transform between their frames, as the
// operator measured it.
bool adjacent(const hal::sim::World& w, const std::string& ra, const std::string& rb) {
  for (const hal::sim::Link& l : w.links) {
    const std::string& fa = w.find_place(l.from)->room;
    const std::string& fb = w.find_place(l.to)->room;
    if ((fa == ra && fb == rb) || (fa == rb && fb == ra)) return true;
  }
  return false;
}

void submit_or_throw(controller::core::Controller& ctl, const Command& c) {
  if (!ctl.submit(c))
    throw std::runtime_error(std::string("the controller's inbox is full (") + to_string(c.type()) +
                             "): raise ControllerOptions::inbox_capacity");
}

// Submits the transforms between adjacent rooms and the links of the world file.
void submit_network(const hal::sim::World& w, controller::core::Controller& ctl, TeachReport& rep) {
  const controller::map::WorldMap& map = ctl.map();
  for (std::size_t a = 0; a < w.rooms.size(); ++a)
    for (std::size_t b = a + 1; b < w.rooms.size(); ++b) {
      const std::string& ra = w.rooms[a].name;
      const std::string& rb = w.rooms[b].name;
      if (!map.find_room(ra).valid() || !map.find_room(rb).valid() || !adjacent(w, ra, rb)) continue;
      submit_or_throw(ctl, command::set_room_transform(ra, rb, w.rooms[b].frame.inverse() * w.rooms[a].frame));
      ++rep.transforms;
    }
  for (const hal::sim::Link& l : w.links) {
    submit_or_throw(ctl, command::add_link(l.from, l.to, l.confidence));
    ++rep.links;
    if (l.bidirectional) {
      submit_or_throw(ctl, command::add_link(l.to, l.from, l.confidence));
      ++rep.links;
    }
  }
}

}  // namespace

TeachReport teach_world(hal::sim::Simulator& sim, RunLoop& loop,
                        const std::function<void(int, int)>& progress,
                        const RunLoop::EventSink& on_event) {
  const hal::sim::World& w = sim.world();
  const controller::core::Controller& ctl = loop.controller();
  TeachReport rep;
  const std::uint64_t start_us = sim.now_us();
  const int total = static_cast<int>(w.viewpoints.size() + w.places.size());
  int done = 0;
  double sweep_s = 0.0;
  auto swept = [&] {
    rep.sonar_readings += ctl.snapshot().sweep_sonar_readings;
    rep.sonar_dropped += ctl.snapshot().sweep_sonar_dropped;
    if (progress) progress(++done, total);
  };
  for (const hal::sim::Viewpoint& vp : w.viewpoints) {
    sweep_s += sweep_at(sim, loop, vp.room, vp.pose, command::add_room_viewpoint(vp.room),
                        EventType::kViewpointAdded, on_event);
    ++rep.viewpoints;
    swept();
  }
  for (const hal::sim::Place& p : w.places) {
    sweep_s += sweep_at(sim, loop, p.room, p.pose, command::teach_place(p.name, p.room),
                        EventType::kPlaceTaught, on_event);
    ++rep.places;
    swept();
  }
  submit_network(w, loop.controller(), rep);
  rep.rooms = ctl.map().room_count();
  rep.sweep_seconds_mean = total > 0 ? sweep_s / total : 0.0;
  rep.simulated_seconds = static_cast<double>(sim.now_us() - start_us) * 1e-6;
  return rep;
}

void apply_network(RunLoop& loop, const TeachReport& taught, const RunLoop::EventSink& on_event) {
  int pending = taught.transforms + taught.links;
  std::string failure;
  loop.run_until([&] { return pending == 0 || !failure.empty(); }, 10, [&](const Event& e) {
    if (e.type() == EventType::kRoomTransformSet || e.type() == EventType::kLinkAdded) --pending;
    if (e.type() == EventType::kCommandRejected) failure = refusal(e);
    if (on_event) on_event(e);
  });
  if (!failure.empty()) throw std::runtime_error("teaching the network failed: " + failure);
  if (pending != 0) throw std::runtime_error("teaching the network failed: no answer from the controller");
  // Comparing every place with every other takes a few ticks of work after the last sweep.
  const controller::core::Snapshot& s = loop.controller().snapshot();
  if (!loop.run_until([&] { return !s.similarity_pending; }, 100000, on_event))
    throw std::runtime_error("comparing the place grids did not finish");
}

TeachReport load_or_teach(const std::string& db_path, hal::sim::Simulator& sim, RunLoop& loop) {
  TeachReport r;
  if (load_taught_map(db_path, expectation_of(sim.world()), loop.controller(), &r.map_generation)) {
    r.loaded = true;
    r.rooms = loop.controller().map().room_count();
    r.places = loop.controller().map().place_count();
    return r;
  }
  Progress progress("teaching " + sim.world().name, 1000);
  r = teach_world(sim, loop, [&](int d, int t) { progress.update(static_cast<std::uint64_t>(d * 1000 / t)); });
  apply_network(loop, r, nullptr);
  return r;
}

}  // namespace magellan::host::sim

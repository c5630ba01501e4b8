#include <catch2/catch.hpp>

#include <cmath>

#include "alloc_counter.hpp"
#include "controller/core/controller.hpp"
#include "hal/sim/simulator.hpp"

using namespace magellan;
using controller::core::Command;
using controller::core::CommandType;
using controller::core::Controller;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;
using controller::core::Name;

namespace {

// The library of the NCARAI world with one room grid from a sweep at the start, so that
// continuous localization has something to register on.
struct Rig {
  sim::Simulator sim;
  Controller ctl;
  Rig(std::uint64_t seed, const ControllerOptions& o)
      : sim(sim::load_world("ncarai"), hal::default_robot_config(), sim::default_sim_config(), seed),
        ctl(sim.config(), o) {}
  const sim::Room& library() const { return *sim.world().find_room("library"); }
  hal::Pose2 in_library(const hal::Pose2& world) const { return library().frame.inverse() * world; }
  void step(const std::function<void(const Event&)>& sink) {
    const hal::CommandFrame c = ctl.tick(sim.read());
    sim.write(c);
    sim.advance();
    Event e;
    while (ctl.poll(e)) sink(e);
  }
  // Sets the pose and sweeps a viewpoint of the library there.
  void teach_start() {
    Command set;
    set.type = CommandType::kSetPose;
    set.pose = in_library(sim.world().start);
    set.name = Name("library");
    ctl.submit(set);
    Command sweep;
    sweep.type = CommandType::kAddRoomViewpoint;
    sweep.name = Name("library");
    ctl.submit(sweep);
    bool done = false;
    for (int t = 0; t < 3000 && !done; ++t)
      step([&](const Event& e) { done = done || e.type == EventType::kViewpointAdded; });
    REQUIRE(done);
  }
};

Command go_to(hal::Vec2 p, std::uint32_t id) {
  Command c;
  c.type = CommandType::kGoToPose;
  c.pose = {p.x, p.y, 0.0};
  c.id = id;
  return c;
}

}  // namespace

TEST_CASE("tick performs no heap allocation over 10,000 ticks with localization running",
          "[integration]") {
  ControllerOptions o;
  o.localization.maturity_m = 1.0;  // many registrations in the run
  Rig rig(31, o);
  rig.teach_start();
  // Back and forth in the library between the start and the lounge archway.
  const hal::Vec2 legs[] = {rig.in_library({5.2, 8.6, 0}).translation(),
                            rig.in_library({5.2, 2.2, 0}).translation()};
  std::uint32_t id = 0;
  rig.ctl.submit(go_to(legs[0], ++id));
  std::uint64_t in_tick = 0, corrected = 0, rejected = 0;
  for (int t = 0; t < 10000; ++t) {
    const hal::SensorFrame frame = rig.sim.read();
    hal::CommandFrame c;
    {
      test::AllocationScope scope;
      c = rig.ctl.tick(frame);
      Event e;
      while (rig.ctl.poll(e)) {
        if (e.type == EventType::kGoalReached || e.type == EventType::kGoalFailed) {
          ++id;
          rig.ctl.submit(go_to(legs[(id + 1) % 2], id));
        }
        corrected += e.type == EventType::kPoseCorrected;
        rejected += e.type == EventType::kRegistrationRejected;
      }
      in_tick += scope.allocations();
    }
    rig.sim.write(c);
    rig.sim.advance();
  }
  CHECK(in_tick == 0);
  // Localization really ran: grids matured and were registered, and corrections were applied.
  CHECK(corrected > 10);
  CHECK(rig.ctl.snapshot().registrations_accepted == corrected);
  CHECK(rig.ctl.snapshot().registrations_rejected == rejected);
  CHECK(rig.ctl.localizer().stats().grids_started > corrected);
}

TEST_CASE("continuous localization keeps the pose nearer the truth than odometry alone",
          "[integration]") {
  auto run = [](bool localize) {
    ControllerOptions o;
    o.localization.enabled = localize;
    Rig rig(32, o);
    rig.teach_start();
    const hal::Vec2 legs[] = {rig.in_library({5.2, 8.6, 0}).translation(),
                              rig.in_library({5.2, 2.2, 0}).translation()};
    std::uint32_t id = 0;
    rig.ctl.submit(go_to(legs[0], ++id));
    double err_sum = 0.0;
    int n = 0;
    for (int t = 0; t < 6000; ++t) {
      const hal::Pose2 truth = rig.in_library(rig.sim.truth().pose);
      rig.step([&](const Event& e) {
        if (e.type == EventType::kGoalReached || e.type == EventType::kGoalFailed) {
          ++id;
          rig.ctl.submit(go_to(legs[(id + 1) % 2], id));
        }
      });
      const hal::Pose2 est = rig.ctl.snapshot().odometry.pose;
      err_sum += std::hypot(est.x - truth.x, est.y - truth.y);
      ++n;
    }
    return err_sum / n;
  };
  const double with = run(true), without = run(false);
  INFO("mean error with localization " << with << " m, odometry alone " << without << " m");
  CHECK(with < 0.5 * without);
  CHECK(with < 0.10);
}

TEST_CASE("a room change drops the short-term grids and moves the pose into the new frame",
          "[integration]") {
  Rig rig(33, ControllerOptions{});
  const char* why = nullptr;
  REQUIRE(rig.ctl.map().add_room("annex", &why) >= 0);
  rig.teach_start();
  const hal::Pose2 library_to_annex{1.0, -2.0, 0.5};
  REQUIRE(rig.ctl.map().set_room_transform(rig.ctl.map().find_room("library"),
                                           rig.ctl.map().find_room("annex"), library_to_annex, &why));
  rig.ctl.submit(go_to(rig.in_library({5.2, 8.6, 0}).translation(), 1));
  for (int t = 0; t < 40; ++t) rig.step([](const Event&) {});
  REQUIRE(rig.ctl.snapshot().short_term_grids_live > 0);
  const hal::Pose2 before = rig.ctl.snapshot().odometry.pose;
  Command room;
  room.type = CommandType::kSetRoom;
  room.name = Name("annex");
  rig.ctl.submit(room);
  bool changed = false;
  rig.step([&](const Event& e) { changed = changed || e.type == EventType::kRoomChanged; });
  REQUIRE(changed);
  CHECK(rig.ctl.snapshot().active_room == rig.ctl.map().find_room("annex"));
  CHECK(rig.ctl.snapshot().short_term_grids_live == 0);  // the annex has no room grid
  const hal::Pose2 expected = library_to_annex * before;
  const hal::Pose2 now = rig.ctl.snapshot().odometry.pose;
  CHECK(std::hypot(now.x - expected.x, now.y - expected.y) < 0.05);  // plus one period of travel
  CHECK(rig.ctl.localizer().stats().dropped > 0);
}

#include <catch2/catch.hpp>

#include <cmath>

#include "controller/core/controller.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/controller_rig.hpp"

using namespace magellan;
namespace command = controller::core::command;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;

namespace {

// The library of the NCARAI world with one room grid from a sweep at the start, so that
// continuous localization has something to register on.
struct Rig : test::Rig {
  Rig(std::uint64_t seed, const ControllerOptions& o) : test::Rig("ncarai", seed, o) {}
  hal::Pose2 in_library(const hal::Pose2& world) const { return in_room("library", world); }
  // Sets the pose and sweeps a viewpoint of the library there.
  void teach_start() {
    submit(command::set_pose(in_library(sim.world().start), "library"));
    submit(command::add_room_viewpoint("library"));
    REQUIRE(run_until_event(EventType::kViewpointAdded, 3000) != nullptr);
  }
};

controller::core::Command go_to(hal::Vec2 p, std::uint32_t id) {
  return command::go_to({p.x, p.y, 0.0}, false, id);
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
        if (e.type() == EventType::kGoalReached || e.type() == EventType::kGoalFailed) {
          ++id;
          rig.ctl.submit(go_to(legs[(id + 1) % 2], id));
        }
        corrected += e.type() == EventType::kPoseCorrected;
        rejected += e.type() == EventType::kRegistrationRejected;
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
      rig.step(1, [&](const Event& e) {
        if (e.type() == EventType::kGoalReached || e.type() == EventType::kGoalFailed) {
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
  rig.submit(command::set_pose({}, "annex"));  // a room with no grid yet
  rig.teach_start();
  const hal::Pose2 library_to_annex{1.0, -2.0, 0.5};
  rig.submit(command::set_room_transform("library", "annex", library_to_annex));
  REQUIRE(rig.run_until_event(EventType::kRoomTransformSet, 2) != nullptr);
  rig.ctl.submit(go_to(rig.in_library({5.2, 8.6, 0}).translation(), 1));
  for (int t = 0; t < 40; ++t) rig.step();
  REQUIRE(rig.ctl.snapshot().short_term_grids_live > 0);
  const hal::Pose2 before = rig.ctl.snapshot().odometry.pose;
  rig.submit(command::set_room("annex"));
  rig.step();
  REQUIRE(rig.events.last_of<controller::core::RoomChanged>() != nullptr);
  CHECK(rig.ctl.snapshot().active_room == rig.ctl.map().find_room("annex"));
  CHECK(rig.ctl.snapshot().short_term_grids_live == 0);  // the annex has no room grid
  const hal::Pose2 expected = library_to_annex * before;
  const hal::Pose2 now = rig.ctl.snapshot().odometry.pose;
  CHECK(std::hypot(now.x - expected.x, now.y - expected.y) < 0.05);  // plus one period of travel
  CHECK(rig.ctl.localizer().stats().dropped > 0);
}

TEST_CASE("the slot view shows each short-term grid live from where it started", "[integration]") {
  Rig rig(34, ControllerOptions{});
  rig.teach_start();
  const controller::localization::Localizer& loc = rig.ctl.localizer();
  REQUIRE(loc.slot_count() == rig.ctl.options().short_term_grids);
  for (int i = 0; i < loc.slot_count(); ++i) CHECK_FALSE(loc.slot(i).live);  // the sweep reset them
  rig.ctl.submit(go_to(rig.in_library({5.2, 8.6, 0}).translation(), 1));
  for (int t = 0; t < 60; ++t) rig.step();
  int live = 0;
  for (int i = 0; i < loc.slot_count(); ++i) {
    const auto s = loc.slot(i);
    if (!s.live) continue;
    ++live;
    // A grid starts on the pose of its first fused frame, where odometry had come that far.
    CHECK(s.start_distance_m <= rig.ctl.snapshot().odometry.distance_m);
    CHECK(std::isfinite(s.origin.x));
  }
  CHECK(live == rig.ctl.snapshot().short_term_grids_live);
  CHECK(live > 0);
}

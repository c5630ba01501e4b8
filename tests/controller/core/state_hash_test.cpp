// The state hash covers what determines future behaviour: two controllers that differ in any
// of these hash differently, and two fed the same inputs hash the same.
#include <catch2/catch.hpp>

#include "tests/support/controller_rig.hpp"

using namespace magellan;
namespace command = controller::core::command;
using controller::core::ControllerOptions;
using controller::core::EventType;

namespace {

// Two rigs on the same world and seed, stepped in lockstep.
struct Twins {
  test::Rig a, b;
  explicit Twins(const ControllerOptions& oa = {}, const ControllerOptions& ob = {})
      : a("ncarai", 5, oa), b("ncarai", 5, ob) {}
  void submit(const controller::core::Command& c) {
    a.submit(c);
    b.submit(c);
  }
  void step(int n = 1) {
    a.step(n);
    b.step(n);
  }
  bool same() const { return a.ctl.state_hash() == b.ctl.state_hash(); }
};

const hal::Pose2 kStart{-3.3, -1.95, -1.5707963267948966};  // library_south, library frame

}  // namespace

TEST_CASE("the state hash sees the commands waiting in the inbox", "[unit]") {
  Twins t;
  REQUIRE(t.same());
  t.a.submit(command::teach_place("alpha", "library"));
  t.b.submit(command::teach_place("alphb", "library"));
  CHECK_FALSE(t.same());  // the same count, different contents
}

TEST_CASE("the state hash sees the sweep's command, purpose and progress", "[integration]") {
  Twins t;
  t.submit(command::set_pose(kStart, "library"));
  t.step();
  REQUIRE(t.same());
  // Two place sweeps that differ only in the name the place will get.
  t.a.submit(command::teach_place("alpha", "library"));
  t.b.submit(command::teach_place("omega", "library"));
  t.step(20);
  REQUIRE(t.a.ctl.snapshot().activity == controller::core::Activity::kSweeping);
  CHECK_FALSE(t.same());

  Twins v;  // a viewpoint sweep against a recognition sweep from the same pose
  v.submit(command::set_pose(kStart, "library"));
  v.step();
  v.a.submit(command::add_room_viewpoint("library"));
  v.b.submit(command::recognize());
  v.step();
  CHECK_FALSE(v.same());

  Twins w;  // the same sweep, one tick further on
  w.submit(command::set_pose(kStart, "library"));
  w.submit(command::add_room_viewpoint("library"));
  w.step(10);
  const std::uint64_t h10 = w.a.ctl.state_hash();
  CHECK(w.same());
  w.a.step();
  CHECK(w.a.ctl.state_hash() != h10);
}

TEST_CASE("the state hash sees how far a recognition job has got", "[integration]") {
  ControllerOptions slow, fast;
  slow.job_budget_per_tick = 2000;
  fast.job_budget_per_tick = 4000;
  Twins t(slow, fast);
  t.submit(command::set_pose(kStart, "library"));
  t.submit(command::add_room_viewpoint("library"));
  REQUIRE(t.a.run_until_event(EventType::kViewpointAdded, 3000));
  REQUIRE(t.b.run_until_event(EventType::kViewpointAdded, 3000));
  t.submit(command::teach_place("here", "library"));
  REQUIRE(t.a.run_until_event(EventType::kPlaceTaught, 3000));
  REQUIRE(t.b.run_until_event(EventType::kPlaceTaught, 3000));
  REQUIRE(t.same());  // the budgets have not mattered yet
  t.submit(command::recognize());
  t.a.run_until([&] { return t.a.ctl.snapshot().activity == controller::core::Activity::kRecognizing; }, 3000);
  t.b.run_until([&] { return t.b.ctl.snapshot().activity == controller::core::Activity::kRecognizing; }, 3000);
  REQUIRE(t.same());  // both at the start of the job
  t.step(2);  // the rotated copies (one tick at either budget), then the first search slice
  REQUIRE(t.a.ctl.snapshot().activity == controller::core::Activity::kRecognizing);
  CHECK_FALSE(t.same());  // one has done twice the search work of the other
}

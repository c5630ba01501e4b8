#include <catch2/catch.hpp>

#include "hal/nomad200_units.hpp"
#include "tests/support/sim_test_util.hpp"
#include "tests/support/test_worlds.hpp"

using namespace magellan;
using namespace magellan::hal::sim;
using namespace magellan::hal::sim::test;

namespace {
// Bit of the bumper arc containing a bearing relative to the steering heading.
std::uint32_t arc_bit(double rel, int segments) {
  const double arc = hal::kTwoPi / segments;
  return 1u << static_cast<int>(hal::wrap_angle_positive(rel + 0.5 * arc) / arc);
}
}  // namespace

TEST_CASE("driving into a wall stops at the wall with the facing bumper pressed", "[unit]") {
  const auto r = robot();
  const double R = r.base.radius_m;
  Simulator sim(wall_world(2.0), r, default_sim_config(), 4);
  sim.set_sensors({false, false, false});
  bool pressed = false;
  for (int k = 0; k < 80; ++k) {
    sim.write(drive(0.6));
    sim.advance();
    // Never through, never into: the body stays on this side of the wall.
    REQUIRE(2.0 - sim.truth().pose.x >= R - 1e-3);
    pressed = pressed || sim.read().bumpers != 0;
  }
  CHECK(pressed);
  CHECK(2.0 - sim.truth().pose.x == Approx(R).margin(1e-3));
  CHECK(sim.truth().translation_mps == 0.0);
  // Steering 0 faces the wall: arc 0 (centred on the steering heading).
  CHECK((sim.read().bumpers & 1u) != 0);
  CHECK(sim.stats().bumper_contacts > 0);
  // The wheels stall: pushing on moves neither the robot nor its encoders.
  const double x = sim.truth().pose.x;
  const double enc = sim.read().encoder_x_m;
  run(sim, drive(0.6), 50);
  CHECK(sim.truth().pose.x <= x + 1e-6);
  CHECK(sim.read().encoder_x_m == enc);
  CHECK(2.0 - sim.truth().pose.x >= R - 1e-3);
  // Backing off releases the bumper.
  run(sim, drive(-0.3), 10);
  CHECK(sim.read().bumpers == 0);
  CHECK(2.0 - sim.truth().pose.x > R + 0.1);
}

TEST_CASE("the encoders count only the motion that happened before the contact", "[unit]") {
  const auto r = robot();
  Simulator sim(wall_world(2.0), r, SimConfig{}, 4);  // no slip: encoders equal truth
  run(sim, drive(0.5), 100);
  CHECK(sim.read().encoder_x_m == Approx(2.0 - r.base.radius_m).margin(0.5 * hal::nomad200::kMetresPerIn10 + 1e-5));
}

TEST_CASE("an oblique contact presses the arc facing the wall, not arc 0", "[unit]") {
  const auto r = robot();
  const double R = r.base.radius_m;
  Simulator sim(wall_world(2.0), r, SimConfig{}, 4);
  sim.place_robot({0, 0, hal::deg_to_rad(30)}, 0.0);
  run(sim, drive(0.5), 120);
  CHECK(2.0 - sim.truth().pose.x == Approx(R).margin(1e-3));
  CHECK(sim.truth().pose.y > 0.5);  // it travelled up along its heading, not sideways
  // The wall lies at bearing -30 degrees from the steering heading.
  CHECK(sim.read().bumpers == arc_bit(hal::deg_to_rad(-30), r.base.bumper_segments));
  CHECK((sim.read().bumpers & 1u) == 0);
}

TEST_CASE("a robot in a box never leaves it whatever it is told", "[unit]") {
  const auto r = robot();
  Simulator sim(box_world(3, 2), r, default_sim_config(), 8);
  sim.set_sensors({false, false, false});
  hal::Rng rng(3);
  for (int k = 0; k < 3000; ++k) {
    if (k % 20 == 0) {
      sim.write(drive(rng.uniform(-0.7, 0.7), rng.uniform(-1.5, 1.5)));
    }
    sim.advance();
    const auto& p = sim.truth().pose;
    REQUIRE(p.x >= r.base.radius_m - 1e-3);
    REQUIRE(p.x <= 3 - r.base.radius_m + 1e-3);
    REQUIRE(p.y >= r.base.radius_m - 1e-3);
    REQUIRE(p.y <= 2 - r.base.radius_m + 1e-3);
  }
  CHECK(sim.stats().bumper_contacts > 10);
}

TEST_CASE("a person blocks the robot like a wall, and waits rather than walk into it", "[unit]") {
  const auto r = robot();
  const double R = r.base.radius_m;
  World w;
  Person p;
  p.name = "still";
  p.path = {{2.0, 0.0}};
  p.radius_m = 0.25;
  w.people.push_back(p);
  Simulator sim(w, r, SimConfig{}, 1);
  run(sim, drive(0.5), 80);
  CHECK(2.0 - sim.truth().pose.x == Approx(R + 0.25).margin(1e-3));
  CHECK((sim.read().bumpers & 1u) != 0);
  // Without people the way is free.
  sim.set_people_enabled(false);
  run(sim, drive(0.5), 40);
  CHECK(sim.truth().pose.x > 3.0);

  // Someone walking straight at a robot standing still stops short of it.
  World w2;
  Person q;
  q.name = "walker";
  q.path = {{4.0, 0.0}, {-4.0, 0.0}};
  q.speed_mps = 1.2;
  q.radius_m = 0.25;
  w2.people.push_back(q);
  Simulator sim2(w2, r, SimConfig{}, 1);
  double closest = 1e9;
  for (int k = 0; k < 100; ++k) {
    sim2.advance();
    closest = std::min(closest, (sim2.people()[0].position - sim2.truth().pose.translation()).norm());
  }
  CHECK(closest >= R + 0.25);
  CHECK(closest < R + 0.25 + 0.06);  // it came close and waited there
  CHECK(sim2.people()[0].position.x > 0.0);
  CHECK(sim2.truth().pose.x == 0.0);  // and did not push the robot
}

TEST_CASE("a person kept waiting by the robot turns round after their patience", "[unit]") {
  const auto r = robot();
  for (const bool loop : {false, true}) {
    World w;
    Person q;
    q.name = "walker";
    q.path = loop ? std::vector<Vec2>{{4.0, 0.0}, {-4.0, 0.0}, {-4.0, 3.0}, {4.0, 3.0}}
                  : std::vector<Vec2>{{4.0, 0.0}, {-4.0, 0.0}};
    q.loop = loop;
    q.speed_mps = 1.0;
    q.patience_s = 3.0;
    w.people.push_back(q);
    Simulator sim(w, r, SimConfig{}, 1);
    // Walking at the robot from x = 4, the person reaches it after about 3.5 s.
    auto gap = [&] { return (sim.people()[0].position - sim.truth().pose.translation()).norm(); };
    int waited = 0;
    for (int k = 0; k < 90; ++k) {
      sim.advance();
      waited += gap() < r.base.radius_m + q.radius_m + 0.06;
    }
    INFO("loop " << loop);
    // Waiting, for about the patience, then walking back the way they came (2.5 s of it).
    CHECK(waited >= 25);
    CHECK(waited <= 35);
    CHECK(sim.people()[0].position.x > 2.0);
    CHECK(gap() > 1.5);
    // The simulator's truth counts it: about the patience kept waiting, one turn back.
    CHECK(sim.stats().people_kept_waiting_s == Approx(q.patience_s).margin(0.2));
    CHECK(sim.stats().people_turned_back == 1);
  }
}

TEST_CASE("people walk their paths: loops, back and forth, pauses", "[unit]") {
  Person loop;
  loop.path = {{0, 0}, {2, 0}, {2, 1}};
  loop.speed_mps = 1.0;
  loop.loop = true;
  PersonWalker a(loop);
  auto walk = [](PersonWalker& w, double t, double dt) {
    while (t > 1e-12) {
      const double h = std::min(dt, t);
      w.commit(w.propose(h));
      t -= h;
    }
  };
  walk(a, 2.5, 0.1);
  CHECK(a.position().x == Approx(2.0));
  CHECK(a.position().y == Approx(0.5));
  // Perimeter 2 + 1 + sqrt(5): after a full lap it is back at the start.
  walk(a, 3.0 + std::sqrt(5.0) - 2.5, 0.05);
  CHECK(a.position().x == Approx(0.0).margin(1e-6));
  CHECK(a.position().y == Approx(0.0).margin(1e-6));

  Person line;
  line.path = {{0, 0}, {3, 0}};
  line.speed_mps = 1.5;
  line.pause_s = 1.0;
  PersonWalker b(line);
  walk(b, 2.0, 0.1);   // at the end after 2 s, pausing
  CHECK(b.position().x == Approx(3.0));
  walk(b, 0.9, 0.1);
  CHECK(b.position().x == Approx(3.0));
  walk(b, 1.1, 0.1);   // pause over at 3 s, then 1 s back
  CHECK(b.position().x == Approx(1.5));
  // A single point stands still.
  Person still;
  still.path = {{1, 1}};
  PersonWalker c(still);
  walk(c, 5.0, 0.1);
  CHECK(c.position() == Vec2{1, 1});
}

TEST_CASE("a closed door blocks rays and the robot, an open one does not", "[unit]") {
  const auto r = robot();
  Simulator sim(door_world(true), r, SimConfig{}, 1);
  CHECK(sim.cast({3, 2}, 0.0, 20.0) == Approx(2.0));
  run(sim, drive(0.5), 80);
  CHECK(5.0 - sim.truth().pose.x == Approx(r.base.radius_m).margin(1e-3));
  // Sonar 0 sits at the door: closer than it can measure.
  CHECK(sim.read().sonar_range_m[0] == Approx(r.sonar.min_range_m).margin(0.002));
  sim.set_door("gate", false);
  CHECK(sim.cast({3, 2}, 0.0, 20.0) == Approx(7.0));
  run(sim, drive(0.5), 60);
  CHECK(sim.truth().pose.x > 6.0);
  sim.set_door("gate", true);  // shut behind the robot
  CHECK(sim.cast({3, 2}, 0.0, 20.0) == Approx(2.0));
  CHECK_THROWS_WITH(sim.set_door("back_door", true), Catch::Contains("back_door"));
}

TEST_CASE("a layout moves furniture: rays hit it at the new place, not the old", "[unit]") {
  Simulator sim(fixture_world("three_rooms"), robot(), SimConfig{}, 1);
  sim.set_people_enabled(false);
  // The lab table at (2.5, 2.5), 1.6 x 0.8: a ray up from (2.5, 1.5) meets its south side.
  CHECK(sim.cast({2.5, 1.5}, hal::kPi / 2, 1.0) == Approx(0.6).margin(1e-9));
  // The cart at (5.5, 2.0) and nothing yet at the crate's place (10, 3.5).
  CHECK(sim.cast({5.5, 1.0}, hal::kPi / 2, 1.0) < 1.0);
  CHECK(sim.cast({9.0, 3.5}, 0.0, 1.5) == Approx(1.5));
  // Where the table will go, (3.0, 7.5), a ray from (3.0, 6.8) up is free for 0.3 m.
  CHECK(sim.cast({3.0, 6.8}, hal::kPi / 2, 0.3) == Approx(0.3));

  sim.apply_layout("rearranged");
  CHECK(sim.cast({2.5, 1.5}, hal::kPi / 2, 1.0) == Approx(1.0));  // gone from the old place
  CHECK(sim.cast({3.0, 6.8}, hal::kPi / 2, 0.3) < 0.3);            // at the new one
  CHECK(sim.cast({5.5, 1.0}, hal::kPi / 2, 1.0) == Approx(1.0));   // the cart is removed
  CHECK(sim.cast({9.0, 3.5}, 0.0, 1.5) == Approx(0.7));            // the crate appeared
  // Applying it again changes nothing more; reset restores the taught arrangement.
  sim.apply_layout("rearranged");
  CHECK(sim.world().furniture.size() == fixture_world("three_rooms").furniture.size());
  sim.reset_layout();
  CHECK(sim.cast({2.5, 1.5}, hal::kPi / 2, 1.0) == Approx(0.6).margin(1e-9));
  CHECK_THROWS_WITH(sim.apply_layout("tidy"), Catch::Contains("tidy"));
}

// Fault injection in the simulator (docs/faults.md): specs, world files, and what each fault
// does to the frames the robot reports.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "hal/io/config_error.hpp"
#include "hal/nomad200_units.hpp"
#include "hal/sim/fault.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/support/sim_test_util.hpp"

using namespace magellan;
using namespace magellan::hal::sim;
using hal::sim::test::drive;
using hal::sim::test::robot;
using hal::sim::test::run;

namespace {
// ncarai with its people (they are switched off where a test compares positions).
Simulator ncarai(std::uint64_t seed = 3) { return Simulator(load_world("ncarai"), robot(), default_sim_config(), seed); }
double in10(double m) { return hal::nomad200::in10_to_metres(hal::nomad200::metres_to_in10(m)); }
}  // namespace

TEST_CASE("fault specs parse, print back and refuse what they cannot be", "[unit]") {
  const Fault f = parse_fault_spec("sonar-stuck:sensor=3,range=1.25,start=10,duration=5");
  CHECK(f.kind == FaultKind::kSonarStuck);
  CHECK(f.sensor == 3);
  CHECK(f.range_m == 1.25);
  CHECK(f.start_s == 10.0);
  CHECK(f.duration_s == 5.0);
  CHECK(describe(f) == "sonar-stuck:sensor=3,range=1.25,start=10,duration=5");
  CHECK(parse_fault_spec(describe(f)).range_m == 1.25);
  CHECK(parse_fault_spec("turret-stall").kind == FaultKind::kTurretStall);
  CHECK_THROWS_WITH(parse_fault_spec("sonar-melted"), Catch::Contains("unknown fault 'sonar-melted'"));
  CHECK_THROWS_WITH(parse_fault_spec("sonar-dead:range=2"), Catch::Contains("takes no key 'range'"));
  CHECK_THROWS_WITH(parse_fault_spec("laser-dropout:probability=1.5"), Catch::Contains("out of range [0, 1]"));
  CHECK_THROWS_WITH(parse_fault_spec("sonar-dead:sensor=nan"), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(parse_fault_spec("sonar-dead:sensor=1.5"), Catch::Contains("whole number"));
  CHECK_THROWS_WITH(parse_fault_spec("sonar-dead:sensor"), Catch::Contains("expected key=value"));
  CHECK_THROWS_WITH(parse_fault_spec("laser-sector:from=3,to=1"), Catch::Contains("from must not exceed to"));
  CHECK(fault_usage().size() == 13);
}

TEST_CASE("a fault naming a sensor the robot lacks is refused when armed", "[unit]") {
  Simulator s = ncarai();
  CHECK_THROWS_WITH(s.inject_faults({parse_fault_spec("sonar-dead:sensor=16")}), Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(s.inject_faults({parse_fault_spec("bumper-stuck:sensor=25")}), Catch::Contains("bumper segments"));
}

TEST_CASE("world files carry [[fault]] tables, checked at their line", "[unit]") {
  const std::string base = R"(name = "box"
start = [0, 0, 0]
[[wall]]
points = [[-3, -3], [3, -3], [3, 3], [-3, 3]]
closed = true
[[room]]
name = "box"
outline = [[-3, -3], [3, -3], [3, 3], [-3, 3]]
frame = [0, 0, 0]
)";
  const World w = parse_world(base + "[[fault]]\nkind = \"sonar-stuck\"\nsensor = 2\nrange = 0.8\nstart = 4\n", "box.toml", ".");
  REQUIRE(w.faults.size() == 1);
  CHECK(w.faults[0].kind == FaultKind::kSonarStuck);
  CHECK(w.faults[0].sensor == 2);
  CHECK(w.faults[0].start_s == 4.0);
  CHECK_THROWS_WITH(parse_world(base + "[[fault]]\nkind = \"sonar-stuck\"\nrange = 40\n", "box.toml", "."),
                    Catch::Contains("box.toml:10") && Catch::Contains("range = 40 is out of range"));
  CHECK_THROWS_WITH(parse_world(base + "[[fault]]\nkind = \"laser-off\"\n", "box.toml", "."),
                    Catch::Contains("unknown fault 'laser-off'"));
}

TEST_CASE("without faults, or before they start, the frames are the same as ever", "[integration]") {
  Simulator plain = ncarai(), armed = ncarai(), empty = ncarai();
  for (Simulator* s : {&plain, &armed, &empty}) s->set_people_enabled(false);
  armed.inject_faults({parse_fault_spec("sonar-noisy:sensor=1,sigma=1,start=1000"),
                       parse_fault_spec("frame-repeat:probability=0.5,start=1000"),
                       parse_fault_spec("encoder-slip:start=1000")});
  empty.inject_faults({});
  for (int t = 0; t < 300; ++t) {
    const hal::CommandFrame c = drive(0.3, t % 50 < 25 ? 0.4 : -0.4, 0.5);
    for (Simulator* s : {&plain, &armed, &empty}) run(*s, c, 1);
    REQUIRE(armed.read().timestamp_us == plain.read().timestamp_us);
    REQUIRE(armed.read().sonar_range_m == plain.read().sonar_range_m);
    REQUIRE(armed.read().laser_range_m == plain.read().laser_range_m);
    REQUIRE(empty.read().encoder_x_m == plain.read().encoder_x_m);
    REQUIRE(armed.truth().pose.x == plain.truth().pose.x);
  }
}

TEST_CASE("sensor faults change the readings, not the truth", "[integration]") {
  Simulator s = ncarai();
  const hal::RobotConfig r = robot();
  s.inject_faults({parse_fault_spec("sonar-stuck:sensor=3,range=1.2"), parse_fault_spec("sonar-dead:sensor=5"),
                   parse_fault_spec("ir-stuck:sensor=2,range=0.2"), parse_fault_spec("bumper-stuck:sensor=4"),
                   parse_fault_spec("laser-sector:from=-5,to=0")});
  for (int t = 0; t < 50; ++t) {
    run(s, drive(0.0, 0.0, 0.8), 1);
    const hal::SensorFrame& f = s.read();
    CHECK(f.sonar_range_m[3] == Approx(in10(1.2)));
    CHECK(f.sonar_range_m[5] == Approx(in10(r.sonar.max_range_m)));
    CHECK(f.ir_range_m[2] == Approx(in10(0.2)));
    CHECK((f.bumpers & (1u << 4)) != 0);
    for (int k = 0; k <= r.laser.rays / 2; ++k) CHECK(f.laser_range_m[k] >= r.laser.max_range_m);
  }
  CHECK(s.stats().bumper_contacts == 0);  // the truth: nothing touched
}

TEST_CASE("laser dropout takes whole scans away", "[integration]") {
  Simulator s = ncarai();
  s.inject_faults({parse_fault_spec("laser-dropout:probability=1,start=1,duration=2")});
  int scans = 0, none = 0;
  for (int t = 0; t < 50; ++t) {
    run(s, drive(0.0, 0.0, 0.5), 1);
    (s.read().laser_count > 0 ? scans : none) += 1;
  }
  CHECK(none == 20);  // 2 s at 10 Hz
  CHECK(scans == 30);
}

TEST_CASE("a stalled turret does not turn, whatever it is commanded", "[integration]") {
  Simulator s = ncarai();
  s.inject_faults({parse_fault_spec("turret-stall:start=0.5")});
  run(s, drive(0.0, 0.0, 1.0), 5);
  const double turret = s.read().encoder_turret_rad;
  const double truth = s.truth().turret_rad;
  run(s, drive(0.0, 0.0, 1.0), 30);
  CHECK(s.read().encoder_turret_rad == turret);
  CHECK(s.truth().turret_rad == truth);
}

TEST_CASE("encoder slip bursts: the wheels count more than the robot travels", "[integration]") {
  SimConfig ideal;
  Simulator s(load_world("ncarai"), robot(), ideal, 1);
  s.set_people_enabled(false);
  s.inject_faults({parse_fault_spec("encoder-slip:every=10,burst=10,slip=0.5")});
  run(s, drive(0.3), 30);
  const double counted = std::hypot(s.read().encoder_x_m, s.read().encoder_y_m);
  CHECK(s.stats().distance_m == Approx(0.5 * counted).margin(0.01));
}

TEST_CASE("frame faults: repeated, late and missing frames", "[integration]") {
  SECTION("repeated frames keep their timestamp") {
    Simulator s = ncarai();
    s.inject_faults({parse_fault_spec("frame-repeat:probability=1,start=0.3,duration=1")});
    run(s, drive(0.2), 3);
    const std::uint64_t t0 = s.read().timestamp_us;
    run(s, drive(0.2), 5);
    CHECK(s.read().timestamp_us == t0);
    run(s, drive(0.2), 10);
    CHECK(s.read().timestamp_us == s.now_us());
  }
  SECTION("late frames lag the clock by the delay") {
    Simulator s = ncarai();
    s.inject_faults({parse_fault_spec("frame-late:delay=0.5")});
    run(s, drive(0.2), 20);
    CHECK(s.now_us() - s.read().timestamp_us == 500000);
  }
  SECTION("missing frames make the next one jump") {
    Simulator s = ncarai();
    s.inject_faults({parse_fault_spec("frame-missing:probability=1,frames=4")});
    const std::uint64_t t0 = s.read().timestamp_us;
    run(s, drive(0.2), 1);
    CHECK(s.read().timestamp_us - t0 == 500000);
    CHECK(s.stats().frames_lost == 4);
  }
  SECTION("garbled frames carry numbers no sensor gives") {
    Simulator s = ncarai();
    s.inject_faults({parse_fault_spec("frame-garbage:probability=1")});
    int odd = 0;
    for (int t = 0; t < 100; ++t) {
      run(s, drive(0.0, 0.0, 0.3), 1);
      const hal::SensorFrame& f = s.read();
      bool bad = !std::isfinite(f.encoder_x_m) || !std::isfinite(f.encoder_turret_rad);
      for (float v : f.sonar_range_m) bad = bad || !std::isfinite(v) || v < 0 || v > 100;
      for (float v : f.ir_range_m) bad = bad || !std::isfinite(v) || v < 0 || v > 100;
      for (int k = 0; k < f.laser_count; ++k) bad = bad || !std::isfinite(f.laser_range_m[k]) || f.laser_range_m[k] < 0 || f.laser_range_m[k] > 100;
      odd += bad;
    }
    CHECK(odd == 100);
  }
}

#include <catch2/catch.hpp>

#include "tests/support/sim_test_util.hpp"
#include "tests/support/test_worlds.hpp"
#include "tests/support/wanderer.hpp"

using namespace magellan;
using namespace magellan::hal::sim;
using namespace magellan::hal::sim::test;

namespace {
// Hash of every SensorFrame field, field by field (no padding bytes).
void hash_frame(hal::Fnv1a& h, const hal::SensorFrame& f) {
  h.add(f.timestamp_us);
  h.add(f.sequence);
  for (float v : f.sonar_range_m) h.add(v);
  h.add(f.sonar_fresh);
  for (float v : f.ir_range_m) h.add(v);
  h.add(f.ir_fresh);
  for (int k = 0; k < f.laser_count; ++k) h.add(f.laser_range_m[static_cast<std::size_t>(k)]);
  h.add(f.laser_count);
  h.add(f.laser_turret_rad);
  h.add(f.encoder_x_m);
  h.add(f.encoder_y_m);
  h.add(f.encoder_steering_rad);
  h.add(f.encoder_turret_rad);
  h.add(f.bumpers);
}

struct Drive {
  std::uint64_t hash;
  SimStats stats;
  double people_moved_m;
};

Drive drive_stream(std::uint64_t seed, int ticks) {
  const auto r = robot();
  Simulator sim(fixture_world("three_rooms"), r, default_sim_config(), seed);
  Wanderer driver(r);
  hal::Fnv1a h;
  const Vec2 start = sim.people()[0].position;
  double moved = 0.0;
  for (int k = 0; k < ticks; ++k) {
    hash_frame(h, sim.read());
    sim.write(driver.command(sim.read()));
    sim.advance();
    moved = std::max(moved, (sim.people()[0].position - start).norm());
  }
  hash_frame(h, sim.read());
  return {h.value(), sim.stats(), moved};
}
}  // namespace

TEST_CASE("the same seed gives the identical sensor stream, another seed another", "[integration]") {
  const Drive a = drive_stream(42, 10000);
  const Drive b = drive_stream(42, 10000);
  const Drive c = drive_stream(43, 10000);
  CHECK(a.hash == b.hash);
  CHECK(a.stats.distance_m == b.stats.distance_m);
  CHECK(a.stats.specular_readings == b.stats.specular_readings);
  CHECK(a.hash != c.hash);
  // The stream is of a robot really driving among people, with all sensors on.
  CHECK(a.stats.ticks == 10000);
  CHECK(a.stats.distance_m > 50.0);
  CHECK(a.people_moved_m > 2.0);
  CHECK(a.stats.sonar_readings == 16u * 10001);
  CHECK(a.stats.ir_readings == 16u * 10001);
  CHECK(a.stats.laser_readings == 21u * 10001);
  CHECK(a.stats.specular_readings > 0);
  CHECK(a.stats.specular_readings < a.stats.sonar_readings / 2);
}

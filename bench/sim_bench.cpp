// Simulated periods per second with every sensor on (16 sonar cones of 7 rays with specular
// bounces, 16 IR beams, a 21-ray laser scan), the robot driving and people walking.
#include <benchmark/benchmark.h>

#include "hal/io/robot_config_file.hpp"
#include "hal/sim/ray_index.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/support/test_buildings.hpp"
#include "tests/support/wanderer.hpp"

using namespace magellan;
using namespace magellan::hal::sim;

namespace {

void run_ticks(benchmark::State& state, World world, double cell_m = 0.0) {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  SimConfig cfg = default_sim_config();
  if (cell_m > 0.0) cfg.index_cell_m = cell_m;
  Simulator sim(std::move(world), robot, cfg, 7);
  test::Wanderer driver(robot);
  for (auto _ : state) {
    sim.write(driver.command(sim.read()));
    sim.advance();
    benchmark::DoNotOptimize(sim.read().sonar_range_m[0]);
  }
  state.SetItemsProcessed(state.iterations());  // items_per_second = ticks per second
  const auto& c = sim.index().counters();
  const auto& s = sim.stats();
  state.counters["segments"] = sim.index().segment_count();
  state.counters["rays_per_tick"] = static_cast<double>(c.rays) / static_cast<double>(s.ticks + 1);
  state.counters["cells_per_ray"] = static_cast<double>(c.cells) / static_cast<double>(c.rays);
  state.counters["tests_per_ray"] = static_cast<double>(c.tests) / static_cast<double>(c.rays);
  state.counters["specular_frac"] = static_cast<double>(s.specular_readings) / static_cast<double>(s.sonar_readings);
  state.counters["m_driven"] = s.distance_m;
}

// The three-room lab of tests/data/worlds/three_rooms.toml (about 270 segments) with its
// three people walking.
void BM_SimTickThreeRooms(benchmark::State& state) {
  run_ticks(state, test::fixture_world("three_rooms"));
}
BENCHMARK(BM_SimTickThreeRooms);

// The same with other bucket sizes (cm), to choose the default.
void BM_SimTickCellSize(benchmark::State& state) {
  run_ticks(state, test::fixture_world("three_rooms"), static_cast<double>(state.range(0)) * 0.01);
}
BENCHMARK(BM_SimTickCellSize)->Arg(25)->Arg(35)->Arg(70)->Arg(100);

// A floor plan of 12 x 8 offices traced into thousands of 0.2 m segments.
void BM_SimTickOfficeFloor(benchmark::State& state) { run_ticks(state, test::office_floor(12, 8)); }
BENCHMARK(BM_SimTickOfficeFloor);

// One ray through the index, for the cost per cast.
void BM_RayCast(benchmark::State& state) {
  const World w = test::fixture_world("three_rooms");
  std::vector<Segment> segs = w.walls;
  for (const auto& f : w.furniture)
    for (const auto& s : f.segments()) segs.push_back(s);
  const RayIndex index(segs);
  hal::Rng rng(3);
  std::vector<std::pair<Vec2, Vec2>> rays;
  for (int i = 0; i < 4096; ++i) rays.emplace_back(Vec2{rng.uniform(0.5, 13.5), rng.uniform(0.5, 9.5)}, hal::unit(rng.uniform(0, hal::kTwoPi)));
  std::size_t k = 0;
  hal::RayHit hit;
  for (auto _ : state) {
    const auto& r = rays[k++ & 4095];
    benchmark::DoNotOptimize(index.cast(r.first, r.second, 6.5, &hit));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RayCast);

}  // namespace

BENCHMARK_MAIN();

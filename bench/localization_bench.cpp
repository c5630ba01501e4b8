// Continuous localization speed (paper 2.4): registration of one mature short-term grid (a
// 2.4 m drive with the turret scanning) against a swept room grid, whole and in per-tick
// slices of the default job budget, and fusing one tick's readings into a short-term grid.
#include <benchmark/benchmark.h>
#include <cmath>
#include <vector>

#include "controller/core/options.hpp"
#include "controller/localization/registration.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

namespace {

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::localization::Registration;
using controller::localization::RegistrationOptions;
namespace testing = controller::testing;

struct Case {
  EvidenceGrid room, short_term;
  hal::Pose2 origin, initial;
};

std::vector<Case>& cases() {
  static std::vector<Case> all = [] {
    std::vector<Case> v(8);
    hal::Rng rng(77);
    const hal::RobotConfig robot = hal::io::default_robot_config();
    const controller::grid::SensorFuser sweep_fuser({}, robot);
    controller::grid::SensorFuserOptions drive_options;
    drive_options.use_sonar = false;
    const controller::grid::SensorFuser drive_fuser(drive_options, robot);
    for (Case& c : v) {
      const testing::Scene scene = testing::random_room(rng, 1.6);
      for (const hal::Pose2& p : {hal::Pose2{0, 0, 0}, hal::Pose2{1.0, 0.4, 1.0}, hal::Pose2{-1.0, -0.5, 2.0}})
        testing::sweep(c.room, sweep_fuser, robot, scene, {}, p);
      c.origin = {rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-3.1, 3.1)};
      for (int k = 0; k <= 60; ++k) {  // 0.04 m per tick, turret at 90 deg/s
        const hal::Pose2 rel{0.04 * k, 0.0, 0.0};
        const hal::Pose2 world = c.origin * rel;
        const double turret = hal::deg_to_rad(9.0 * k);
        const hal::SensorFrame f = testing::render_frame(scene, robot, world.translation(), world.theta + turret, true);
        drive_fuser.fuse(c.short_term, {rel.x, rel.y, turret}, f);
      }
      c.initial = c.origin * hal::Pose2{rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15),
                                        hal::deg_to_rad(rng.uniform(-2.0, 2.0))};
    }
    return v;
  }();
  return all;
}

void BM_RegisterMatureGrid(benchmark::State& state) {
  Registration reg(RegistrationOptions{});
  std::size_t i = 0;
  std::int64_t evaluations = 0, runs = 0;
  for (auto _ : state) {
    const Case& c = cases()[i++ % cases().size()];
    reg.start(c.short_term, c.room, c.initial);
    while (reg.step(std::int64_t{1} << 40) != controller::match::SearchStatus::kDone) {}
    benchmark::DoNotOptimize(reg.result().score);
    evaluations += reg.result().evaluations;
    ++runs;
  }
  state.counters["evaluations"] = static_cast<double>(evaluations) / static_cast<double>(runs);
}
BENCHMARK(BM_RegisterMatureGrid)->Unit(benchmark::kMillisecond);

// The recovery search (+-18 in / +-6 deg) the localizer falls back on after rejections.
void BM_RegisterRecoverySearch(benchmark::State& state) {
  Registration reg(RegistrationOptions{});
  std::size_t i = 0;
  std::int64_t evaluations = 0, runs = 0;
  for (auto _ : state) {
    const Case& c = cases()[i++ % cases().size()];
    reg.start(c.short_term, c.room, c.initial, true);
    while (reg.step(std::int64_t{1} << 40) != controller::match::SearchStatus::kDone) {}
    benchmark::DoNotOptimize(reg.result().score);
    evaluations += reg.result().evaluations;
    ++runs;
  }
  state.counters["evaluations"] = static_cast<double>(evaluations) / static_cast<double>(runs);
}
BENCHMARK(BM_RegisterRecoverySearch)->Unit(benchmark::kMillisecond);

// The same, sliced as the controller slices it: one step per tick of the default budget.
void BM_RegisterSlicedPerTick(benchmark::State& state) {
  Registration reg(RegistrationOptions{});
  const std::int64_t budget = controller::core::ControllerOptions{}.job_budget_per_tick;
  std::size_t i = 0;
  std::int64_t ticks = 0, runs = 0;
  for (auto _ : state) {
    const Case& c = cases()[i++ % cases().size()];
    reg.start(c.short_term, c.room, c.initial);
    do ++ticks; while (reg.step(budget) != controller::match::SearchStatus::kDone);
    ++runs;
  }
  state.counters["ticks"] = static_cast<double>(ticks) / static_cast<double>(runs);
}
BENCHMARK(BM_RegisterSlicedPerTick)->Unit(benchmark::kMillisecond);

// One tick's laser and IR readings fused into a short-term grid.
void BM_FuseTickIntoShortTermGrid(benchmark::State& state) {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  controller::grid::SensorFuserOptions o;
  o.use_sonar = false;
  const controller::grid::SensorFuser fuser(o, robot);
  hal::Rng rng(3);
  const testing::Scene scene = testing::random_room(rng, 1.6);
  const hal::SensorFrame f = testing::render_frame(scene, robot, {0.0, 0.0}, 0.3, true);
  EvidenceGrid g;
  for (auto _ : state) benchmark::DoNotOptimize(fuser.fuse(g, {0.0, 0.0, 0.3}, f).cells);
}
BENCHMARK(BM_FuseTickIntoShortTermGrid)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

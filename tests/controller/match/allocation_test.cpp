// Fusing readings, evaluating matches and stepping searches allocate nothing once the objects
// are constructed (docs/architecture.md).
#include <catch2/catch.hpp>

#include <memory>
#include <vector>

#include "controller/match/hill_climb.hpp"
#include "controller/match/multi_grid_search.hpp"
#include "controller/match/reference_score.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::match::GlobalSearch;
using controller::match::Metric;
using controller::match::PooledGrid;
using controller::match::RotatedGridSet;

TEST_CASE("fusing, matching and searching allocate nothing after construction", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const controller::grid::SensorFuser fuser({}, robot);
  hal::Rng rng(51);
  const controller::testing::Scene scene = controller::testing::random_room(rng);
  std::vector<hal::SensorFrame> frames;
  for (int l = 0; l < 36; ++l)
    frames.push_back(controller::testing::render_frame(scene, robot, {0.1, 0.0}, 0.17 * l, true));
  EvidenceGrid stored, rec, copy;
  RotatedGridSet set({360}, 128, 128);
  PooledGrid pooled({GlobalSearch::required_block(5)}, 128, 128);
  PooledGrid pooled2({GlobalSearch::required_block(5)}, 128, 128);
  PooledGrid pooled3({GlobalSearch::required_block(5)}, 128, 128);
  controller::match::HillClimb climb({});
  GlobalSearch search({}, 360);
  controller::match::MultiGridSearch multi({}, 360);
  // Three grids: the probes and their ordering run too.
  const PooledGrid* grids[] = {&pooled, &pooled2, &pooled3};

  std::uint64_t allocations = 0;
  int checksum = 0;
  {
    const test::AllocationScope scope;
    for (const hal::SensorFrame& f : frames) {
      checksum += fuser.fuse(stored, {0.0, 0.0, 0.0}, f).cells;
      checksum += fuser.fuse(rec, {0.05, -0.1, 0.3}, f).cells;
    }
    copy.copy_from(stored);
    checksum += static_cast<int>(copy.state_hash() & 0xff);
    set.prepare(rec);
    pooled.prepare(stored);
    pooled2.prepare(rec);
    pooled3.prepare(copy);
    checksum +=
        controller::match::reference_score(rec, stored, {1.5, -0.5, 0.3}, Metric::kKnownOnly);
    checksum += controller::match::fast_score(set, 17, pooled, 0, 2, -3, Metric::kThreeState);
    climb.start(rec, stored, Metric::kKnownOnly, {0.4, -0.8, 0.3});
    while (climb.step(5) != controller::match::SearchStatus::kDone) {
    }
    search.start(set, pooled, Metric::kThreeState);
    while (search.step(1000) != controller::match::SearchStatus::kDone) {
    }
    multi.start(set, grids, Metric::kThreeState);
    while (multi.step(1000) != controller::match::SearchStatus::kDone) {
    }
    checksum += climb.result().score + search.result().score + multi.best().score;
    allocations = scope.allocations();
  }
  CHECK(allocations == 0);
  CHECK(checksum > 0);
  CHECK(search.result().valid);
  CHECK(multi.best().valid);
}

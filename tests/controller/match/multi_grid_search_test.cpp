#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "controller/base/units.hpp"
#include "controller/match/multi_grid_search.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::match::GlobalSearch;
using controller::match::Metric;
using controller::match::MultiGridSearch;
using controller::match::PooledGrid;
using controller::match::RotatedGridSet;
using controller::match::SearchStatus;

namespace {

struct Places {
  std::vector<controller::testing::Scene> scenes;
  std::vector<std::unique_ptr<EvidenceGrid>> grids;
  std::vector<std::unique_ptr<PooledGrid>> pooled;
  std::vector<const PooledGrid*> pointers;
};

Places make_places(hal::Rng& rng, int n) {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const controller::grid::SensorFuser fuser({}, robot);
  Places p;
  for (int i = 0; i < n; ++i) {
    p.scenes.push_back(controller::testing::random_room(rng));
    p.grids.push_back(std::make_unique<EvidenceGrid>());
    controller::testing::sweep(*p.grids.back(), fuser, robot, p.scenes.back(), {}, {});
    p.pooled.push_back(std::make_unique<PooledGrid>(
        controller::match::PooledGridOptions{GlobalSearch::required_block(5)}, 128, 128));
    REQUIRE(p.pooled.back()->prepare(*p.grids.back()));
    p.pointers.push_back(p.pooled.back().get());
  }
  return p;
}

}  // namespace

TEST_CASE("recognition among several places: right place, exact two best", "[integration]") {
  hal::Rng rng(41);
  const Places places = make_places(rng, 6);
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const controller::grid::SensorFuser fuser({}, robot);
  RotatedGridSet set({360}, 128, 128);
  MultiGridSearch multi({}, 360);
  GlobalSearch single({}, 360);
  for (const int place : {4, 1}) {
    const hal::Pose2 at{rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-3.1, 3.1)};
    EvidenceGrid rec;
    controller::testing::sweep(rec, fuser, robot, places.scenes[place], at, at);
    REQUIRE(set.prepare(rec));
    REQUIRE(multi.start(set, places.pointers, Metric::kThreeState));
    multi.step(INT64_MAX);
    REQUIRE(multi.status() == SearchStatus::kDone);
    CHECK(multi.best_index() == place);
    REQUIRE(multi.best().valid);
    CHECK(std::abs(multi.best().pose.x - at.x) <= controller::base::kPaperCell_m);
    CHECK(std::abs(multi.best().pose.y - at.y) <= controller::base::kPaperCell_m);
    CHECK(std::abs(hal::wrap_angle(multi.best().pose.theta - at.theta)) <= hal::deg_to_rad(1.0));
    CHECK(multi.place_margin() > 0);
    // Each grid searched alone: the two best lattice scores are exact, the rest lower.
    std::vector<int> alone;
    std::int64_t alone_evaluations = 0;
    for (const PooledGrid* g : places.pointers) {
      GlobalSearch::Request r{Metric::kThreeState};
      r.best_only = true;
      REQUIRE(single.start(set, *g, r));
      single.step(INT64_MAX);
      alone.push_back(single.lattice_score());
      alone_evaluations += single.result().evaluations;
    }
    const int cap = controller::match::MultiGridSearchOptions{}.place_margin_cap;
    CHECK(multi.lattice_score(place) == alone[place]);
    int runner = -1;  // the exact second-best grid
    for (int i = 0; i < 6; ++i) {
      if (i == place) continue;
      CHECK(alone[i] < alone[place]);
      CHECK((multi.lattice_score(i) == -1 || multi.lattice_score(i) == alone[i]));
      if (runner < 0 || alone[i] > alone[runner]) runner = i;
    }
    // The margin is exact below the cap, and the cap beyond it.
    CHECK(multi.place_margin() == std::min(alone[place] - alone[runner], cap));
    if (alone[place] - alone[runner] < cap) {
      CHECK(multi.second_index() == runner);
      CHECK(multi.lattice_score(runner) == alone[runner]);
    }
    CHECK(multi.best().score >= alone[place]);
    CHECK(multi.evaluations() < alone_evaluations);  // the floor prunes the losing places
  }
}

TEST_CASE("recognition among places gives the same result however it is sliced", "[unit]") {
  hal::Rng rng(42);
  const Places places = make_places(rng, 3);
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const controller::grid::SensorFuser fuser({}, robot);
  EvidenceGrid rec;
  const hal::Pose2 at{0.1, 0.2, -1.0};
  controller::testing::sweep(rec, fuser, robot, places.scenes[2], at, at);
  RotatedGridSet set({360}, 128, 128);
  REQUIRE(set.prepare(rec));
  MultiGridSearch multi({}, 360);
  auto run = [&](std::int64_t budget) {
    REQUIRE(multi.start(set, places.pointers, Metric::kThreeState));
    while (multi.step(budget) != SearchStatus::kDone) {
    }
    return std::tuple{multi.best_index(),           multi.best().transform, multi.best().score,
                      multi.best().runner_up_score, multi.place_margin(),   multi.evaluations()};
  };
  const auto whole = run(INT64_MAX);
  CHECK(std::get<0>(whole) == 2);
  CHECK(run(1) == whole);
  CHECK(run(7) == whole);
}

TEST_CASE("recognition refuses more grids than it has room for", "[unit]") {
  hal::Rng rng(43);
  const Places places = make_places(rng, 3);
  RotatedGridSet set({360}, 128, 128);
  REQUIRE(set.prepare(*places.grids[0]));
  controller::match::MultiGridSearchOptions o;
  o.max_grids = 2;
  MultiGridSearch multi(o, 360);
  CHECK_FALSE(multi.start(set, places.pointers, Metric::kThreeState));
  CHECK(multi.status() == SearchStatus::kIdle);
  CHECK(multi.start(set, std::span(places.pointers).first(2), Metric::kThreeState));
}

TEST_CASE("the paper's matcher recognizes a place within its heading prior", "[integration]") {
  hal::Rng rng(44);
  const Places places = make_places(rng, 5);
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const controller::grid::SensorFuser fuser({}, robot);
  MultiGridSearch multi({}, 360);
  const hal::Pose2 at{0.21, -0.13, hal::deg_to_rad(3.5)};  // inside +-0.6 m, +-5 deg
  EvidenceGrid rec;
  controller::testing::sweep(rec, fuser, robot, places.scenes[3], at, at);
  REQUIRE(multi.start_paper(rec, places.pointers, Metric::kThreeState, {}));
  while (multi.step(50) != SearchStatus::kDone) {
  }
  CHECK(multi.best_index() == 3);
  CHECK(std::abs(multi.best().pose.x - at.x) <= controller::base::kPaperCell_m);
  CHECK(std::abs(multi.best().pose.y - at.y) <= controller::base::kPaperCell_m);
  // A local climb on two different sweeps: the score's peak itself is a degree or so off.
  CHECK(std::abs(multi.best().pose.theta - at.theta) <= hal::deg_to_rad(1.5));
  for (int i = 0; i < 5; ++i) CHECK(multi.lattice_score(i) > 0);  // every grid scored
  CHECK(multi.place_margin() > 0);
  CHECK(multi.best().reference_evaluations == multi.best().evaluations);
}

TEST_CASE("probing first changes the work, not the answer, ties included", "[integration]") {
  hal::Rng rng(47);
  const Places places = make_places(rng, 5);
  // Place 2 is stored twice (indices 2 and 5): equal scores must go to the one taught first.
  std::vector<const PooledGrid*> stored = places.pointers;
  stored.push_back(places.pointers[2]);
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const controller::grid::SensorFuser fuser({}, robot);
  RotatedGridSet set({360}, 128, 128);
  controller::match::MultiGridSearchOptions plain;
  plain.probe_roots = 0;
  MultiGridSearch without(plain, 360), with({}, 360);
  std::int64_t work_without = 0, work_with = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const int place = trial % 5;
    const hal::Pose2 at{rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-3.1, 3.1)};
    EvidenceGrid rec;
    controller::testing::sweep(rec, fuser, robot, places.scenes[place], at, at);
    REQUIRE(set.prepare(rec));
    for (MultiGridSearch* m : {&without, &with}) {
      REQUIRE(m->start(set, stored, Metric::kThreeState));
      m->step(INT64_MAX);
      REQUIRE(m->status() == SearchStatus::kDone);
    }
    INFO("trial " << trial);
    CHECK(with.best_index() == without.best_index());
    CHECK(with.lattice_score(with.best_index()) == without.lattice_score(without.best_index()));
    CHECK(with.place_margin() == without.place_margin());
    if (with.place_margin() < plain.place_margin_cap) {  // the runner-up is exact too
      CHECK(with.second_index() == without.second_index());
      CHECK(with.lattice_score(with.second_index()) ==
            without.lattice_score(without.second_index()));
    }
    CHECK(with.best().score == without.best().score);
    CHECK(with.best().transform.x == without.best().transform.x);
    CHECK(with.best().transform.y == without.best().transform.y);
    CHECK(with.best().transform.theta == without.best().transform.theta);
    CHECK(with.best().margin == without.best().margin);
    if (place == 2) {  // a tie: exact, and the grid taught first wins
      CHECK(with.best_index() == 2);
      CHECK(with.second_index() == 5);
      CHECK(with.place_margin() == 0);
      CHECK(without.best_index() == 2);
      CHECK(without.second_index() == 5);
    }
    work_without += without.evaluations();
    work_with += with.evaluations();
  }
  CHECK(work_with < work_without);
}

#include <catch2/catch.hpp>

#include <cmath>

#include "controller/base/units.hpp"
#include "controller/match/hill_climb.hpp"
#include "controller/match/reference_score.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::grid::SensorFuser;
using controller::match::CellTransform;
using controller::match::from_pose;
using controller::match::HillClimb;
using controller::match::HillClimbOptions;
using controller::match::MatchResult;
using controller::match::Metric;
using controller::match::SearchStatus;

namespace {

// A room grid from three viewpoints (frame = the room's) and a short-term grid from two
// points of a short path, in a frame at `short_term_world`.
struct Registration {
  EvidenceGrid room, short_term;
  hal::Pose2 truth;
};

void build(Registration& r, hal::Rng& rng) {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SensorFuser fuser({}, robot);
  const controller::testing::Scene scene = controller::testing::random_room(rng, 1.6);
  for (const hal::Pose2& v :
       {hal::Pose2{0, 0, 0}, hal::Pose2{1.0, 0.4, 1.0}, hal::Pose2{-1.0, -0.5, 2.0}})
    controller::testing::sweep(r.room, fuser, robot, scene, {}, v);
  r.truth = {rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-3.1, 3.1)};
  controller::testing::sweep(r.short_term, fuser, robot, scene, r.truth, r.truth);
  const hal::Pose2 ahead = r.truth * hal::Pose2{0.6, 0.0, 0.3};
  controller::testing::sweep(r.short_term, fuser, robot, scene, r.truth, ahead);
}

MatchResult climb(HillClimb& h, const Registration& r, const CellTransform& initial,
                  std::int64_t budget) {
  REQUIRE(h.start(r.short_term, r.room, Metric::kKnownOnly, initial));
  int calls = 0;
  while (h.step(budget) != SearchStatus::kDone) REQUIRE(++calls < 100000);
  return h.result();
}

}  // namespace

TEST_CASE("registration recovers offsets up to 6 in and 2 deg", "[integration]") {
  hal::Rng rng(11);
  HillClimb h(HillClimbOptions{});
  const double res = controller::base::kPaperCell_m;
  const double e = controller::base::inches(6), a = hal::deg_to_rad(2.0);
  const double errors[][3] = {{e, 0, 0},
                              {0, -e, 0},
                              {0, 0, a},
                              {-e, e, -a},
                              {e, e, a},
                              {-e, -e, a},
                              {0.5 * e, -e, -0.5 * a},
                              {0.07, 0.03, 0.01}};
  for (int room = 0; room < 4; ++room) {
    Registration r;
    build(r, rng);
    const CellTransform truth = from_pose(r.truth, res);
    for (int i = room; i < 8; i += 4) {
      const CellTransform initial{truth.x + errors[i][0] / res, truth.y + errors[i][1] / res,
                                  truth.theta + errors[i][2]};
      const MatchResult m = climb(h, r, initial, 1 << 20);
      INFO("room " << room << " error " << i << " found " << m.transform.x - truth.x << ", "
                   << m.transform.y - truth.y << ", "
                   << hal::rad_to_deg(m.transform.theta - truth.theta));
      REQUIRE(m.valid);
      CHECK(h.converged());
      CHECK(std::abs(m.transform.x - truth.x) <= 1.0);
      CHECK(std::abs(m.transform.y - truth.y) <= 1.0);
      CHECK(std::abs(m.transform.theta - truth.theta) <= hal::deg_to_rad(0.5));
      CHECK(m.score >=
            controller::match::reference_score(r.short_term, r.room, initial, Metric::kKnownOnly));
      CHECK(m.score == controller::match::reference_score(r.short_term, r.room, m.transform,
                                                          Metric::kKnownOnly));
      CHECK(m.has_runner_up);
      CHECK(m.margin == m.score - m.runner_up_score);
      CHECK(m.margin > 0);
      CHECK(m.evaluations == m.reference_evaluations);
      CHECK(m.evaluations < 400);
    }
  }
}

TEST_CASE("a hill climb gives the same result however it is sliced", "[unit]") {
  hal::Rng rng(12);
  Registration r;
  build(r, rng);
  const CellTransform start = from_pose(r.truth * hal::Pose2{0.1, -0.12, 0.03}, controller::base::kPaperCell_m);
  HillClimb h(HillClimbOptions{});
  const MatchResult whole = climb(h, r, start, 1 << 30);
  for (const std::int64_t budget : {1, 7}) {
    const MatchResult sliced = climb(h, r, start, budget);
    CHECK(sliced.transform == whole.transform);
    CHECK(sliced.score == whole.score);
    CHECK(sliced.runner_up_score == whole.runner_up_score);
    CHECK(sliced.runner_up == whole.runner_up);
    CHECK(sliced.evaluations == whole.evaluations);
  }
  // A budget of 1 really takes one evaluation per call.
  REQUIRE(h.start(r.short_term, r.room, Metric::kKnownOnly, start));
  h.step(1);
  CHECK(h.evaluations() == 1);
  h.step(0);
  CHECK(h.evaluations() == 1);
}

TEST_CASE("a hill climb stays inside its bounds", "[unit]") {
  hal::Rng rng(13);
  Registration r;
  build(r, rng);
  HillClimbOptions o;
  o.max_offset_m = 0.05;
  o.max_rotation_rad = hal::deg_to_rad(0.5);
  HillClimb h(o);
  // Start 4 cells and 3 deg off: the climb cannot reach the truth and stops at its bounds.
  const double res = controller::base::kPaperCell_m;
  const CellTransform truth = from_pose(r.truth, res);
  const CellTransform start{truth.x + 4, truth.y - 4, truth.theta + hal::deg_to_rad(3.0)};
  const MatchResult m = climb(h, r, start, 1 << 20);
  CHECK(std::abs(m.transform.x - start.x) <= 0.05 / res + 1e-9);
  CHECK(std::abs(m.transform.y - start.y) <= 0.05 / res + 1e-9);
  CHECK(std::abs(m.transform.theta - start.theta) <= hal::deg_to_rad(0.5) + 1e-9);
}

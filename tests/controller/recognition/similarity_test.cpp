// Look-alike places (map::Similarity, SimilarityJob) and the recognizer's rules that use them:
// a place taught twice is its own twin, an answer among twins is ambiguous whatever the
// margin and lists both with their poses, and a pose prior picks the one the robot is at.
#include <catch2/catch.hpp>

#include <limits>

#include "controller/map/world_map.hpp"
#include "controller/match/global_search.hpp"
#include "controller/recognition/recognizer.hpp"
#include "controller/recognition/similarity_job.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::map::PlaceId;
using controller::map::Refusal;
using controller::map::RoomId;
using controller::recognition::Ambiguity;
using controller::recognition::RecognitionResult;
using controller::recognition::RecognitionStatus;
using controller::recognition::Recognizer;
using controller::recognition::RecognizerOptions;
using controller::recognition::SimilarityJob;

namespace {

// Two rooms 10 m apart in one frame; places 0 and 1 are the same room seen from the same spot
// in each (twins: one at (0, 0), the other at (10, 0)), place 2 a room of its own.
struct Twins {
  hal::RobotConfig robot = hal::io::default_robot_config();
  controller::grid::EvidenceGridOptions grid;
  controller::grid::SensorFuser fuser{controller::grid::SensorFuserOptions{}, robot};
  controller::map::WorldMap map;
  controller::grid::EvidenceGrid rec{grid};
  controller::testing::Scene twin, other;

  Twins() : map({2, 8, 8}, grid, grid, controller::match::GlobalSearch::required_block(5)) {
    hal::Rng rng(7);
    twin = controller::testing::random_room(rng);
    other = controller::testing::random_room(rng);
    Refusal why = Refusal::kNone;
    const RoomId room = map.add_room("hall", &why);
    const hal::Pose2 at[3] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
    for (int i = 0; i < 3; ++i) {
      static const char* const kNames[3] = {"p0", "p1", "p2"};
    const PlaceId p = map.add_place(kNames[i], room, at[i], &why);
      REQUIRE(p.valid());
      controller::testing::sweep(map.place(p).grid, fuser, robot, i < 2 ? twin : other, {}, {0, 0, 0});
      map.place_grid_changed(p);
    }
  }
  // Runs the similarity job to the end at `budget` units per step; returns the rows completed.
  int compare(std::int64_t budget) {
    SimilarityJob job(RecognizerOptions{}.rotations, RecognizerOptions{}.search.search, 8, grid.width, grid.height);
    for (const PlaceId p : controller::map::places(map)) job.place_changed(p, p.value + 1);
    int rows = 0, steps = 0;
    while (job.pending() && ++steps < 100000) rows += job.step(map, budget).valid();
    return rows;
  }
  RecognitionResult recognize(const controller::recognition::PosePrior& prior = {}) {
    Recognizer r(RecognizerOptions{}, 8, grid.width, grid.height);
    r.start(rec, map, std::nullopt, prior);
    while (r.step(1 << 20) != controller::match::SearchStatus::kDone) {
    }
    return r.result();
  }
};

}  // namespace

TEST_CASE("comparing every place with every other finds the twins", "[unit]") {
  Twins t;
  CHECK(t.compare(1 << 20) == 3);
  for (const PlaceId p : controller::map::places(t.map)) CHECK(t.map.place(p).similarity_complete);
  const auto* s01 = t.map.place(PlaceId(0)).similarity_to(PlaceId(1));
  const auto* s02 = t.map.place(PlaceId(0)).similarity_to(PlaceId(2));
  REQUIRE(s01);
  REQUIRE(s02);
  CHECK(s01->distinctness() < 0.05);  // the same sweep of the same room
  CHECK(s02->distinctness() > 0.5);   // another room
  CHECK(s01->score > s02->score);
  CHECK(t.map.place(PlaceId(0)).similar[0].other == PlaceId(1));  // most alike first
  CHECK(std::hypot(s01->transform.x, s01->transform.y) < 0.05);   // aligned as swept
}

TEST_CASE("the comparison does not depend on how its work is sliced", "[unit]") {
  Twins a, b;
  a.compare(1 << 20);
  b.compare(97);
  for (const PlaceId p : controller::map::places(a.map)) {
    const auto& pa = a.map.place(p);
    const auto& pb = b.map.place(p);
    REQUIRE(pa.similar_count == pb.similar_count);
    for (int i = 0; i < pa.similar_count; ++i) {
      CHECK(pa.similar[static_cast<std::size_t>(i)].other == pb.similar[static_cast<std::size_t>(i)].other);
      CHECK(pa.similar[static_cast<std::size_t>(i)].score == pb.similar[static_cast<std::size_t>(i)].score);
      CHECK(pa.similar[static_cast<std::size_t>(i)].transform == pb.similar[static_cast<std::size_t>(i)].transform);
    }
  }
}

TEST_CASE("an answer among twins is ambiguous and lists both with their poses", "[unit]") {
  Twins t;
  controller::testing::sweep(t.rec, t.fuser, t.robot, t.twin, {0.2, 0.1, 0.5}, {0.2, 0.1, 0.5});
  // Before the comparison the twins tie (margin 0): ambiguous by the margin.
  const RecognitionResult before = t.recognize();
  CHECK(before.status == RecognitionStatus::kAmbiguous);
  t.compare(1 << 20);
  const RecognitionResult r = t.recognize();
  CHECK(r.status == RecognitionStatus::kAmbiguous);
  CHECK(r.ambiguity == Ambiguity::kLookAlike);
  REQUIRE(r.candidate_count >= 2);
  bool saw[2] = {false, false};
  for (int i = 0; i < r.candidate_count; ++i) {
    const auto& c = r.candidates[static_cast<std::size_t>(i)];
    if (c.place.value > 1) continue;
    saw[c.place.value] = true;
    // The robot at (0.2, 0.1) of either twin, in the room frame: 0 at (0, 0), 1 at (10, 0).
    const double x0 = c.place.value == 0 ? 0.0 : 10.0;
    CHECK(std::hypot(c.pose_in_room.x - (x0 + 0.2), c.pose_in_room.y - 0.1) < 0.15);
    CHECK(std::abs(hal::wrap_angle(c.pose_in_room.theta - 0.5)) < 0.05);
  }
  CHECK(saw[0]);
  CHECK(saw[1]);
}

TEST_CASE("a pose prior resolves twins to the one the robot is at, and only then", "[unit]") {
  Twins t;
  controller::testing::sweep(t.rec, t.fuser, t.robot, t.twin, {0.2, 0.1, 0.5}, {0.2, 0.1, 0.5});
  t.compare(1 << 20);
  for (const int at : {0, 1}) {
    // The robot believes it is near twin `at` (0.3 m and 5 deg off).
    const double x0 = at == 0 ? 0.0 : 10.0;
    const RecognitionResult r = t.recognize({true, RoomId(0), {x0 + 0.5, 0.1, 0.58}, 0.5, 0.26});
    CHECK(r.status == RecognitionStatus::kRecognized);
    CHECK(r.resolved_by_prior);
    CHECK(r.place == PlaceId(at));
    CHECK(std::hypot(r.pose_in_room.x - (x0 + 0.2), r.pose_in_room.y - 0.1) < 0.15);
  }
  // A prior halfway between is consistent with neither: still ambiguous, never a guess.
  const RecognitionResult mid = t.recognize({true, RoomId(0), {5.0, 0.0, 0.5}, 0.5, 0.26});
  CHECK(mid.status == RecognitionStatus::kAmbiguous);
  CHECK_FALSE(mid.resolved_by_prior);
}

TEST_CASE("a corridor pins the pose across it and reports it flat along it", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const controller::grid::EvidenceGridOptions g;
  const controller::grid::SensorFuser fuser(controller::grid::SensorFuserOptions{}, robot);
  controller::map::WorldMap map({1, 4, 4}, g, g, controller::match::GlobalSearch::required_block(5));
  Refusal why = Refusal::kNone;
  const RoomId room = map.add_room("r", &why);
  controller::testing::Scene corridor;  // 2 m wide, far longer than a grid: no end in sight
  corridor.walls.push_back({{-40, -1}, {40, -1}});
  corridor.walls.push_back({{-40, 1}, {40, 1}});
  controller::testing::Scene box = controller::testing::box_room(6, 5);
  const PlaceId pc = map.add_place("corridor", room, {}, &why);
  const PlaceId pb = map.add_place("box", room, {0, 20, 0}, &why);
  controller::testing::sweep(map.place(pc).grid, fuser, robot, corridor, {}, {0, 0, 0});
  controller::testing::sweep(map.place(pb).grid, fuser, robot, box, {}, {0, 0, 0});
  map.place_grid_changed(pc);
  map.place_grid_changed(pb);
  auto recognize = [&](const controller::testing::Scene& s, const hal::Pose2& at) {
    controller::grid::EvidenceGrid rec(g);
    controller::testing::sweep(rec, fuser, robot, s, at, at);
    Recognizer r(RecognizerOptions{}, 4, g.width, g.height);
    r.start(rec, map, std::nullopt);
    while (r.step(1 << 20) != controller::match::SearchStatus::kDone) {
    }
    return r.result();
  };
  const RecognitionResult c = recognize(corridor, {0.3, 0.1, 0.2});
  REQUIRE(c.place == pc);
  REQUIRE(c.uncertainty.valid);
  CHECK(c.uncertainty.flat);
  CHECK(std::abs(std::sin(c.uncertainty.major_direction_rad)) < 0.2);  // along x, the corridor
  // An ideal corridor is flat as far as the sensors reach; what ends the tie here is the edge
  // of what the sweep saw sliding over what the place grid saw.
  CHECK(c.uncertainty.major_m > 0.3);
  CHECK(c.uncertainty.minor_m < 0.15);  // across it, pinned to a cell or so
  CHECK(c.uncertainty.major_m > 3.0 * c.uncertainty.minor_m);
  const RecognitionResult b = recognize(box, {0.3, 0.1, 0.2});
  REQUIRE(b.place == pb);
  CHECK_FALSE(b.uncertainty.flat);
  CHECK(b.uncertainty.major_m < 0.3);
}

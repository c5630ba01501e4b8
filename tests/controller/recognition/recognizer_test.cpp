// The recognizer on its own (paper 2.3): places swept in synthetic rooms, a recognition grid
// swept at one of them, and the rules that turn scores into recognized / ambiguous / unknown.
#include <cmath>
#include <catch2/catch.hpp>

#include <limits>

#include "controller/map/world_map.hpp"
#include "controller/match/global_search.hpp"
#include "controller/recognition/recognizer.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::map::PlaceId;
using controller::map::Refusal;
using controller::map::RoomId;
using controller::recognition::RecognitionResult;
using controller::recognition::RecognitionStatus;
using controller::recognition::Recognizer;
using controller::recognition::RecognizerOptions;

namespace {

// Three rooms of different shape, a place swept at a viewpoint of each (the third taught
// twice when `duplicate`), and the recognition grid swept near the second.
struct Scenes {
  hal::RobotConfig robot = hal::io::default_robot_config();
  controller::grid::EvidenceGridOptions grid;
  controller::grid::SensorFuser fuser{controller::grid::SensorFuserOptions{}, robot};
  controller::map::WorldMap map;
  controller::grid::EvidenceGrid rec{grid};
  std::vector<controller::testing::Scene> rooms;

  explicit Scenes(bool duplicate)
      : map({4, 8, 8}, grid, grid, controller::match::GlobalSearch::required_block(RecognizerOptions{}.search.search.window_cells)) {
    hal::Rng rng(42);
    for (int i = 0; i < 3; ++i) rooms.push_back(controller::testing::random_room(rng));
    Refusal why = Refusal::kNone;
    const RoomId room = map.add_room("lab", &why);
    REQUIRE(room.valid());
    for (int i = 0; i < (duplicate ? 4 : 3); ++i) {
      const int scene = std::min(i, 2);
      const PlaceId p = map.add_place("place_" + std::to_string(i), room, {}, &why);
      REQUIRE(p.valid());
      controller::testing::sweep(map.place(p).grid, fuser, robot, rooms[scene], {}, {0, 0, 0});
      map.place_grid_changed(p);
    }
    // 0.2 m and 40 deg away from place 1's centre and heading.
    controller::testing::sweep(rec, fuser, robot, rooms[1], {0.2, -0.1, hal::deg_to_rad(40)},
                               {0.2, -0.1, hal::deg_to_rad(40)});
  }

  RecognitionResult recognize(const RecognizerOptions& o, std::int64_t budget = 1 << 20,
                              int* slices = nullptr) {
    Recognizer r(o, 8, grid.width, grid.height);
    r.start(rec, map, std::nullopt);
    int n = 0;
    while (r.step(budget) != controller::match::SearchStatus::kDone) ++n;
    if (slices) *slices = n;
    return r.result();
  }
};

}  // namespace

TEST_CASE("the recognizer finds the place and the pose the grid was swept at", "[unit]") {
  Scenes s(false);
  const RecognitionResult r = s.recognize(RecognizerOptions{});
  CHECK(r.status == RecognitionStatus::kRecognized);
  CHECK(r.place == PlaceId(1));
  CHECK(r.room == RoomId(0));
  CHECK(std::hypot(r.pose_in_place.x - 0.2, r.pose_in_place.y + 0.1) < 0.06);
  CHECK(std::abs(hal::wrap_angle(r.pose_in_place.theta - hal::deg_to_rad(40))) < hal::deg_to_rad(1.5));
  CHECK(r.margin >= RecognizerOptions{}.min_margin);
  CHECK(r.agreement > RecognizerOptions{}.min_agreement);
}

TEST_CASE("the unknown and ambiguous thresholds turn the same scores into other answers", "[unit]") {
  Scenes s(false);
  const RecognitionResult base = s.recognize(RecognizerOptions{});
  REQUIRE(base.status == RecognitionStatus::kRecognized);
  RecognizerOptions o;
  o.min_agreement = base.agreement + 0.01;  // asks for more agreement than the match has
  const RecognitionResult unknown = s.recognize(o);
  CHECK(unknown.status == RecognitionStatus::kUnknown);
  CHECK(unknown.place == base.place);  // the same best match, judged differently
  CHECK(unknown.score == base.score);
  o = RecognizerOptions{};
  o.min_margin = base.margin + 1;  // asks for a larger lead than the runner-up leaves
  CHECK(s.recognize(o).status == RecognitionStatus::kAmbiguous);
  o.min_margin = base.margin;  // exactly the lead: still recognized
  CHECK(s.recognize(o).status == RecognitionStatus::kRecognized);
}

TEST_CASE("the lead an answer needs grows with the evidence the best place does not explain", "[unit]") {
  Scenes s(false);
  const RecognitionResult base = s.recognize(RecognizerOptions{});
  REQUIRE(base.status == RecognitionStatus::kRecognized);
  // The known cells that disagree with the best place: three standard deviations of their sum.
  const int disagree = base.known - static_cast<int>(std::lround(base.agreement * base.known));
  REQUIRE(disagree > 0);
  const int sigmas3 = static_cast<int>(std::ceil(3.0 * std::sqrt(static_cast<double>(disagree))));
  CHECK(std::abs(base.margin_needed - std::max(RecognizerOptions{}.min_margin, sigmas3)) <= 1);
  CHECK(base.margin >= base.margin_needed);
  RecognizerOptions o;
  o.min_margin = 0;
  o.margin_sigmas = 0.0;  // no floor and no noise: the lead needed is nothing
  CHECK(s.recognize(o).margin_needed == 0);
  // Asking for more standard deviations than the lead holds turns the same scores ambiguous.
  o.margin_sigmas = (base.margin + 1.0) / std::sqrt(static_cast<double>(disagree)) + 0.01;
  const RecognitionResult tie = s.recognize(o);
  CHECK(tie.status == RecognitionStatus::kAmbiguous);
  CHECK(tie.score == base.score);
  CHECK(tie.margin_needed > base.margin);
}

TEST_CASE("two places with the same grid are ambiguous, however high the score", "[unit]") {
  Scenes s(true);  // place_3 is a second sweep of place_2's room
  // Recognize at the third room instead of the second.
  s.rec.clear();
  controller::testing::sweep(s.rec, s.fuser, s.robot, s.rooms[2], {0.1, 0.1, 1.0}, {0.1, 0.1, 1.0});
  const RecognitionResult r = s.recognize(RecognizerOptions{});
  CHECK(r.status == RecognitionStatus::kAmbiguous);
  CHECK((r.place == PlaceId(2) || r.place == PlaceId(3)));
  CHECK(r.place_margin < RecognizerOptions{}.min_margin);
  CHECK(r.agreement > RecognizerOptions{}.min_agreement);
}

TEST_CASE("recognition does not depend on how its work is sliced", "[unit]") {
  Scenes s(false);
  int s1 = 0, s97 = 0, sn = 0;
  const RecognitionResult a = s.recognize(RecognizerOptions{}, 1, &s1);
  const RecognitionResult b = s.recognize(RecognizerOptions{}, 97, &s97);
  const RecognitionResult c = s.recognize(RecognizerOptions{}, std::numeric_limits<std::int64_t>::max() / 4, &sn);
  CHECK(s1 > s97);
  CHECK(s97 > sn);
  for (const RecognitionResult* r : {&b, &c}) {
    CHECK(r->status == a.status);
    CHECK(r->place == a.place);
    CHECK(r->pose_in_room == a.pose_in_room);
    CHECK(r->score == a.score);
    CHECK(r->margin == a.margin);
    CHECK(r->evaluations == a.evaluations);
  }
}

TEST_CASE("pruning places that cannot be among the two best changes only the work", "[unit]") {
  Scenes s(false);
  RecognizerOptions exhaustive;
  exhaustive.search.probe_roots = 0;  // no probe floor: every place searched to its best
  exhaustive.search.place_margin_cap = 1 << 20;
  const RecognitionResult pruned = s.recognize(RecognizerOptions{});
  const RecognitionResult full = s.recognize(exhaustive);
  CHECK(pruned.place == full.place);
  CHECK(pruned.pose_in_room == full.pose_in_room);
  CHECK(pruned.score == full.score);
  CHECK(pruned.status == full.status);
  CHECK(pruned.evaluations < full.evaluations);
}

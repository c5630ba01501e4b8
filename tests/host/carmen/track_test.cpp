// The host's view of a log: the room frame, new ground and revisits, places along the first
// traversal and the later passes that are trials.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "host/carmen/recognition_run.hpp"
#include "host/carmen/track.hpp"
#include "tests/support/log_scenes.hpp"

using namespace magellan;
using host::carmen::Track;

namespace {

// East along the test building's corridor, back west 0.2 m to the south: 0.3 m apart.
hal::carmen::CarmenLog out_and_back() {
  std::vector<hal::Pose2> poses = test::line_poses({-10.0, 0.1}, {10.0, 0.1}, 67);
  const std::vector<hal::Pose2> back = test::line_poses({10.0, -0.1}, {-10.0, -0.1}, 67);
  poses.insert(poses.end(), back.begin(), back.end());
  return test::scene_log(test::test_building(), poses);
}

}  // namespace

TEST_CASE("carmen track: the room frame covers what the robot saw, the way back is a revisit", "[unit]") {
  const hal::carmen::CarmenLog log = out_and_back();
  const Track t = host::carmen::make_track(log, 0.1);
  // The building is 24 x 11 m; the returns fill it, the frame is centred on them.
  CHECK(t.room.width % 2 == 0);
  CHECK(t.room.width * 0.1 >= 24.0);
  CHECK(t.room.width * 0.1 < 36.0);
  CHECK(t.room.height * 0.1 >= 10.0);
  CHECK(std::abs(t.room.in_log.x) < 1.0);
  REQUIRE(t.scans() == 134);
  CHECK(t.poses[0].x == Approx(-10.0 - t.room.in_log.x));
  CHECK(t.distance_m.back() == Approx(40.0 + 0.2).epsilon(1e-3));
  // The way out is new ground; coming back, the scans are revisits once the scans beside them
  // lie more than 10 m of travel behind.
  for (int i = 0; i < 67; ++i) CHECK(t.new_ground[static_cast<std::size_t>(i)]);
  CHECK(t.new_ground[70]);    // the outbound scans beside it were 2 m ago
  CHECK_FALSE(t.new_ground[100]);
  CHECK_FALSE(t.new_ground[133]);
  const std::vector<Track::Run> runs = t.new_runs();
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].first == 0);
  CHECK(runs[0].last > 70);
  CHECK(runs[0].last < 90);
}

TEST_CASE("carmen track: places every spacing along new ground, trials at later passes within 0.5 m", "[unit]") {
  const hal::carmen::CarmenLog log = out_and_back();
  const Track t = host::carmen::make_track(log, 0.1);
  host::carmen::RecognitionRunOptions o;
  o.place_spacing_m = 3.0;
  o.window_m = 4.0;
  const auto places = host::carmen::plan_places(t, o);
  REQUIRE(places.size() >= 7);
  for (std::size_t i = 1; i < places.size(); ++i) {
    CHECK(t.distance_m[static_cast<std::size_t>(places[i].scan)] -
              t.distance_m[static_cast<std::size_t>(places[i - 1].scan)] >= 3.0);
    CHECK(t.new_ground[static_cast<std::size_t>(places[i].scan)]);
  }
  // A window holds the scans within 2 m of travel either side.
  const auto& w = places[2];
  CHECK(t.distance_m[static_cast<std::size_t>(w.scan)] - t.distance_m[static_cast<std::size_t>(w.first)] <= 2.0);
  CHECK(t.distance_m[static_cast<std::size_t>(w.scan)] - t.distance_m[static_cast<std::size_t>(w.first - 1)] > 2.0);
  const auto trials = host::carmen::plan_trials(t, places, o);
  REQUIRE(!trials.empty());
  for (const auto& trial : trials) {
    CHECK(trial.offset_m <= 0.5);
    CHECK(trial.window.scan >= 67);  // on the way back
    CHECK(std::abs(trial.heading_change_deg) > 170.0);
    const auto& p = places[static_cast<std::size_t>(trial.place)];
    CHECK((trial.window.first > p.last || trial.window.last < p.first));  // no scan shared
  }
}

// Grids fused over a stretch of travel: centred on the robot at the centre scan, the held
// scans fused as if the centre had been known from the start; nothing allocated.
#include <catch2/catch.hpp>

#include <vector>

#include "controller/grid/stretch_fuser.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/log_scenes.hpp"

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::grid::SensorFuser;
using controller::grid::StretchFuser;

namespace {

struct Scans {
  hal::RobotConfig robot;
  std::vector<hal::SensorFrame> frames;
  std::vector<hal::Pose2> poses;
};

// Seven scans along the test building's corridor, and a frame without a scan between each.
Scans corridor_scans() {
  const controller::testing::Scene scene = test::test_building();
  const std::vector<hal::Pose2> poses = test::line_poses({-6.0, 0.2}, {-2.0, -0.1}, 7);
  const hal::carmen::CarmenLog log = test::scene_log(scene, poses);
  Scans s{hal::carmen::robot_config(log), {}, {}};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    hal::SensorFrame f = controller::testing::render_frame(scene, s.robot, poses[i].translation(), poses[i].theta, true);
    s.frames.push_back(f);
    s.poses.push_back(poses[i]);
    f.laser_count = 0;  // a period between scans: not one of the stretch's scans
    s.frames.push_back(f);
    s.poses.push_back(poses[i]);
  }
  return s;
}

}  // namespace

TEST_CASE("carmen stretch: a centred stretch equals fusing every scan around the centre pose", "[unit]") {
  const Scans s = corridor_scans();
  const SensorFuser fuser({}, s.robot);
  EvidenceGrid direct, stretched;
  const hal::Pose2 centre = s.poses[6];  // the fourth scan
  for (std::size_t i = 0; i < s.frames.size(); i += 2) {
    const hal::Pose2 p = centre.inverse() * s.poses[i];
    fuser.fuse(direct, {p.x, p.y, p.theta}, s.frames[i]);
  }
  StretchFuser st(3);
  REQUIRE(st.start_centred(7, 3));
  bool done = false;
  std::uint64_t allocations = 0;
  {
    const test::AllocationScope scope;
    for (std::size_t i = 0; i < s.frames.size() && !done; ++i)
      done = st.step(s.frames[i], s.poses[i], s.poses[i].theta, fuser, stretched);
    allocations = scope.allocations();
  }
  CHECK(done);
  CHECK(allocations == 0);
  CHECK(st.taken() == 7);
  CHECK_FALSE(st.active());
  CHECK(st.frame() == centre);
  CHECK(stretched.state_hash() == direct.state_hash());
  CHECK(direct.count(controller::grid::CellState::kOccupied) > 100);
}

TEST_CASE("carmen stretch: a stretch in a fixed frame fuses each scan at its pose in that frame", "[unit]") {
  const Scans s = corridor_scans();
  const SensorFuser fuser({}, s.robot);
  EvidenceGrid direct, stretched;
  for (std::size_t i = 0; i < s.frames.size(); i += 2)
    fuser.fuse(direct, {s.poses[i].x, s.poses[i].y, s.poses[i].theta}, s.frames[i]);
  StretchFuser st(0);  // nothing is held in a fixed frame
  REQUIRE(st.start_in_frame(7, {}));
  int finished_at = -1;
  for (std::size_t i = 0; i < s.frames.size(); ++i)
    if (st.step(s.frames[i], s.poses[i], s.poses[i].theta, fuser, stretched)) finished_at = static_cast<int>(i);
  CHECK(finished_at == 12);  // the seventh scan; the frame after it is not taken
  CHECK(stretched.state_hash() == direct.state_hash());
}

TEST_CASE("carmen stretch: a stretch that would hold more than the capacity, or has no centre scan, is refused", "[unit]") {
  StretchFuser st(4);
  CHECK_FALSE(st.start_centred(0, 0));
  CHECK_FALSE(st.start_centred(5, 5));
  CHECK_FALSE(st.start_centred(12, 5));  // five scans to hold
  CHECK_FALSE(st.start_centred(3, -1));
  CHECK_FALSE(st.start_in_frame(0, {}));
  CHECK_FALSE(st.active());
  CHECK(st.start_centred(12, 4));
  CHECK(st.active());
  st.cancel();
  CHECK_FALSE(st.active());
}

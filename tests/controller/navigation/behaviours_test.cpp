// The reactive behaviours' votes and the arbiter (paper 2.5, DAMN-style arbitration).
#include <catch2/catch.hpp>

#include <cmath>

#include "controller/navigation/arbiter.hpp"
#include "controller/navigation/avoid_obstacles.hpp"
#include "controller/navigation/doorway_centering.hpp"
#include "controller/navigation/escape.hpp"
#include "controller/navigation/move_to_place.hpp"
#include "hal/io/robot_config_file.hpp"

namespace magellan::controller::navigation {
namespace {

struct Scene {
  hal::RobotConfig robot = hal::io::default_robot_config();
  CandidateSet cs{CandidateOptions{}};
  ObstacleMemory mem{ObstacleMemoryOptions{}, robot};
  DriveContext ctx;
  Scene() {
    ctx.pose = {0, 0, 0};
    ctx.radius_m = robot.base.radius_m;
    ctx.obstacles = &mem;
    ctx.from = {0, 0};
    ctx.goal = {5, 0};
  }
  // A wall of points across the way at x, from y0 to y1.
  void wall_x(double x, double y0, double y1) {
    for (double y = y0; y <= y1 + 1e-9; y += 0.05) mem.add_point({{x, y}, 0, PointSource::kIr});
  }
  void wall_y(double y, double x0, double x1) {
    for (double x = x0; x <= x1 + 1e-9; x += 0.05) mem.add_point({{x, y}, 0, PointSource::kIr});
  }
  int index_of(CandidateKind k, double speed, double curvature) const {
    for (int i = 0; i < cs.size(); ++i)
      if (cs[i].kind == k && std::abs(cs[i].speed_mps - speed) < 1e-9 && std::abs(cs[i].curvature_per_m - curvature) < 1e-9)
        return i;
    return -1;
  }
  int best_arc(const Votes& v) const {
    int best = -1;
    for (int i = 0; i < cs.size(); ++i)
      if (cs[i].kind == CandidateKind::kArc && (best < 0 || v[static_cast<std::size_t>(i)] > v[static_cast<std::size_t>(best)]))
        best = i;
    return best;
  }
};

TEST_CASE("the candidate set is fixed: arcs at three speeds, spins, backing, stop", "[unit]") {
  const CandidateSet cs{CandidateOptions{}};
  CHECK(cs.size() == kMaxCandidates);
  int arcs = 0, straight = 0;
  for (int i = 0; i < cs.size(); ++i) {
    arcs += cs[i].kind == CandidateKind::kArc;
    straight += cs[i].kind == CandidateKind::kArc && cs[i].curvature_per_m == 0.0;
  }
  CHECK(arcs == kCurvatures * kSpeeds);
  CHECK(straight == kSpeeds);
}

TEST_CASE("move-to-place votes for the arc towards the place, and for turning on the spot when it is behind", "[unit]") {
  Scene s;
  MoveToPlace move{MoveOptions{}};
  Votes v{};
  move.vote(s.ctx, s.cs, &v);
  CHECK(s.cs[s.best_arc(v)].curvature_per_m == 0.0);
  // The place to the left: a left (positive) curvature wins.
  s.ctx.from = {0, 0};
  s.ctx.goal = {1.0, 1.5};
  move.vote(s.ctx, s.cs, &v);
  CHECK(s.cs[s.best_arc(v)].curvature_per_m > 0.0);
  // Behind: the spin towards it has the highest vote of all.
  s.ctx.goal = {-3, 0.5};
  s.ctx.from = {0, 0};
  move.vote(s.ctx, s.cs, &v);
  int best = 0;
  for (int i = 1; i < s.cs.size(); ++i) if (v[static_cast<std::size_t>(i)] > v[static_cast<std::size_t>(best)]) best = i;
  CHECK(s.cs[best].kind == CandidateKind::kSpin);
  CHECK(s.cs[best].spin_radps > 0.0);
}

TEST_CASE("avoid-obstacles vetoes paths into a wall it cannot stop before, never a turn on the spot", "[unit]") {
  Scene s;
  s.wall_x(0.6, -1.0, 1.0);
  AvoidObstacles avoid{AvoidOptions{}};
  Votes v{};
  Vetoes no{};
  Clearances cl;
  avoid.vote(s.ctx, s.cs, &v, &no, &cl);
  const int fast = s.index_of(CandidateKind::kArc, 0.4, 0.0);
  REQUIRE(fast >= 0);
  CHECK(no[static_cast<std::size_t>(fast)]);
  CHECK(cl.free_m[static_cast<std::size_t>(fast)] < 0.4);
  for (int i = 0; i < s.cs.size(); ++i)
    if (s.cs[i].kind == CandidateKind::kSpin) CHECK_FALSE(no[static_cast<std::size_t>(i)]);
  // Open floor: nothing vetoed, straight on voted highest.
  Scene open;
  avoid.vote(open.ctx, open.cs, &v, &no, &cl);
  for (int i = 0; i < open.cs.size(); ++i) CHECK_FALSE(no[static_cast<std::size_t>(i)]);
  CHECK(v[static_cast<std::size_t>(fast)] >= v[static_cast<std::size_t>(open.index_of(CandidateKind::kArc, 0.4, 2.5))]);
}

TEST_CASE("avoid-obstacles vetoes driving on along someone standing against the flank", "[unit]") {
  // A person (a disc of IR points, 0.25 m) who stopped against the robot's right side, a
  // little ahead of its centre: driving straight on slides the body into them within the
  // first centimetres, although 0.1 m on the nearest point is no nearer than now.
  Scene s;
  const double person_r = 0.25, bearing = -hal::deg_to_rad(86.6);
  const double centre = s.ctx.radius_m + person_r - 0.009;
  const hal::Vec2 c{centre * std::cos(bearing), centre * std::sin(bearing)};
  for (int k = 0; k < 72; ++k) {
    const double a = k * hal::kPi / 36.0;
    s.mem.add_point({{c.x + person_r * std::cos(a), c.y + person_r * std::sin(a)}, 0, PointSource::kIr});
  }
  AvoidObstacles avoid{AvoidOptions{}};
  Votes v{};
  Vetoes no{};
  Clearances cl;
  avoid.vote(s.ctx, s.cs, &v, &no, &cl);
  int straight = 0;
  for (int i = 0; i < s.cs.size(); ++i)
    if (s.cs[i].kind == CandidateKind::kArc && s.cs[i].curvature_per_m == 0.0) {
      INFO("straight on at " << s.cs[i].speed_mps << " m/s");
      CHECK(no[static_cast<std::size_t>(i)]);
      ++straight;
    }
  CHECK(straight == kSpeeds);
  for (int i = 0; i < s.cs.size(); ++i)
    if (s.cs[i].kind == CandidateKind::kSpin) CHECK_FALSE(no[static_cast<std::size_t>(i)]);
}

TEST_CASE("doorway centring aims at the middle of a narrow gap", "[unit]") {
  Scene s;
  // A 1 m doorway 0.5 m ahead, the robot 0.15 m left of its middle.
  s.ctx.pose = {0, 0.15, 0};
  s.wall_y(0.5, 0.3, 1.0);
  s.wall_y(-0.5, 0.3, 1.0);
  DoorwayCentering centre{CenteringOptions{}};
  Votes v{};
  REQUIRE(centre.vote(s.ctx, s.cs, &v));
  CHECK(s.cs[s.best_arc(v)].curvature_per_m < 0.0);  // towards the right, the middle
  // Open floor: silent.
  Scene open;
  CHECK_FALSE(centre.vote(open.ctx, open.cs, &v));
}

TEST_CASE("doorway centring is silent before something the body does not fit past", "[unit]") {
  // A person straight ahead in a corridor has points either side of the heading: a "gap" of
  // their own width between them. Aiming at its middle would aim at them.
  Scene s;
  for (double a = -1.2; a <= 1.2 + 1e-9; a += 0.2)
    s.mem.add_point({{0.8 - 0.25 * std::cos(a), 0.25 * std::sin(a)}, 0, PointSource::kLaser});
  DoorwayCentering centre{CenteringOptions{}};
  Votes v{};
  CHECK_FALSE(centre.vote(s.ctx, s.cs, &v));
  // A 1.2 m doorway the body fits through is one.
  Scene d;
  d.wall_y(0.6, 0.3, 1.0);
  d.wall_y(-0.6, 0.3, 1.0);
  REQUIRE(centre.vote(d.ctx, d.cs, &v));
}

TEST_CASE("escape backs away after standing still too long, but not while it waits for someone ahead", "[unit]") {
  Scene s;
  Votes v{};
  Escape stuck{EscapeOptions{}};
  Escape waiting{EscapeOptions{}};
  bool stuck_escaped = false, waiting_escaped = false;
  // Standing still for 10 s, in 0.1 s ticks; one of them is told every tick that someone is
  // ahead (the caution near people is voting).
  for (int k = 0; k <= 100; ++k) {
    s.ctx.now_us = 1000000 + static_cast<std::uint64_t>(k) * 100000;
    stuck_escaped = stuck.vote(s.ctx, s.cs, &v) || stuck_escaped;
    waiting.hold(s.ctx.now_us);
    waiting_escaped = waiting.vote(s.ctx, s.cs, &v) || waiting_escaped;
  }
  CHECK(stuck_escaped);
  CHECK_FALSE(waiting_escaped);
  // A bumper pressed ahead still makes it escape at once.
  s.ctx.bumpers = 1u;
  s.ctx.bumper_segments = 8;
  waiting.hold(s.ctx.now_us);
  CHECK(waiting.vote(s.ctx, s.cs, &v));
}

TEST_CASE("the arbiter takes the weighted best candidate no behaviour vetoed, slower near obstacles", "[unit]") {
  Scene s;
  Votes a{}, b{};
  Vetoes veto{};
  Clearances cl;
  for (int i = 0; i < s.cs.size(); ++i) cl.free_m[static_cast<std::size_t>(i)] = 1.5, cl.gap_m[static_cast<std::size_t>(i)] = 2.0;
  const int straight = s.index_of(CandidateKind::kArc, 0.4, 0.0), left = s.index_of(CandidateKind::kArc, 0.4, 2.5);
  a[static_cast<std::size_t>(straight)] = 1.0;
  b[static_cast<std::size_t>(left)] = 1.0;
  const AvoidObstacles avoid{AvoidOptions{}};
  const Arbiter arb{ArbiterOptions{}};
  BehaviourVotes bv[] = {{&a, 1.0}, {&b, 2.0}};
  Decision d = arb.decide(s.cs, bv, 2, veto, cl, avoid);
  CHECK(d.chosen == left);  // the heavier behaviour
  CHECK(d.translation_mps > 0.39);
  CHECK(d.steering_radps > 0.0);
  veto[static_cast<std::size_t>(left)] = true;
  d = arb.decide(s.cs, bv, 2, veto, cl, avoid);
  CHECK(d.chosen == straight);
  // Speed falls with clearance: a short free path and a small gap.
  cl.free_m[static_cast<std::size_t>(straight)] = 0.3;
  cl.gap_m[static_cast<std::size_t>(straight)] = 0.1;
  d = arb.decide(s.cs, bv, 2, veto, cl, avoid);
  CHECK(d.chosen == straight);
  CHECK(d.translation_mps < 0.2);
  CHECK(d.translation_mps > 0.0);
  // A silent behaviour does not count.
  BehaviourVotes quiet[] = {{&a, 1.0}, {nullptr, 5.0}};
  veto[static_cast<std::size_t>(left)] = false;
  CHECK(arb.decide(s.cs, quiet, 2, veto, cl, avoid).chosen == straight);
}

}  // namespace
}  // namespace magellan::controller::navigation

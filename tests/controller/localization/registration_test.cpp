#include <catch2/catch.hpp>

#include <cmath>

#include "controller/base/units.hpp"
#include "controller/localization/map_adapter.hpp"
#include "controller/localization/registration.hpp"
#include "controller/match/cell_mapping.hpp"
#include "controller/match/reference_score.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::grid::CellState;
using controller::grid::EvidenceGrid;
using controller::grid::SensorFuser;
using controller::localization::adapt_room_grid;
using controller::localization::AdaptationMemory;
using controller::localization::MapAdaptationOptions;
using controller::localization::Registration;
using controller::localization::RegistrationOptions;
using controller::localization::RegistrationResult;
using controller::localization::RegistrationStatus;
using controller::match::SearchStatus;
namespace testing = controller::testing;

namespace {

const double kRes = controller::base::kPaperCell_m;

// A room grid swept at three viewpoints (frame = the room's), and a short-term grid centred on
// `origin` (room frame, the truth) from readings along a 2.4 m path, as the robot sees while
// driving: IR and the laser (and optionally the sonar) at each step, the turret scanning.
struct Scenario {
  testing::Scene scene;
  EvidenceGrid room, short_term;
  hal::Pose2 origin;
};

void build_room(EvidenceGrid& room, const testing::Scene& scene) {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SensorFuser fuser({}, robot);
  for (const hal::Pose2& v : {hal::Pose2{0, 0, 0}, hal::Pose2{1.0, 0.4, 1.0}, hal::Pose2{-1.0, -0.5, 2.0}})
    testing::sweep(room, fuser, robot, scene, {}, v);
}

// With sonar off, the grid is fused as the localizer's default (LocalizerOptions::fusion).
void drive(EvidenceGrid& g, const testing::Scene& scene, const hal::Pose2& origin,
           bool sonar = false) {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  controller::grid::SensorFuserOptions o;
  o.use_sonar = sonar;
  const SensorFuser fuser(o, robot);
  // A gentle arc at 0.04 m per tick.
  for (int k = 0; k <= 60; ++k) {
    const double s = 0.04 * k;
    const hal::Pose2 rel{s, 0.15 * std::sin(s), 0.15 * std::cos(s)};
    const hal::Pose2 world = origin * rel;
    // Scanning at 90 deg/s for the laser-only grid; the sonar ring covers all around, so with
    // it the turret swings +-60 deg about the path instead.
    const double turret = sonar ? hal::deg_to_rad(60.0) * std::sin(0.5 * k) : hal::deg_to_rad(9.0 * k);
    const hal::SensorFrame f = testing::render_frame(scene, robot, world.translation(), world.theta + turret, true);
    fuser.fuse(g, {rel.x, rel.y, rel.theta + turret}, f);
  }
}

void build(Scenario& s, hal::Rng& rng, bool sonar = false) {
  s.scene = testing::random_room(rng, 1.6);
  build_room(s.room, s.scene);
  s.origin = {rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-3.1, 3.1)};
  drive(s.short_term, s.scene, s.origin, sonar);
}

RegistrationResult run(Registration& r, const EvidenceGrid& st, const EvidenceGrid& room,
                       const hal::Pose2& initial, std::int64_t budget, bool recovery = false) {
  r.start(st, room, initial, recovery);
  int calls = 0;
  while (r.step(budget) != SearchStatus::kDone) REQUIRE(++calls < 100000);
  return r.result();
}

}  // namespace

TEST_CASE("registration recovers offsets up to 6 in and 2 deg within a cell and 0.5 deg",
          "[integration]") {
  hal::Rng rng(5);
  Registration reg(RegistrationOptions{});
  const double e = controller::base::inches(6), a = hal::deg_to_rad(2.0);
  const double errors[][3] = {{e, 0, 0}, {0, -e, 0}, {0, 0, a}, {-e, e, -a},
                              {e, e, a}, {-e, -e, a}, {0.5 * e, -e, -0.5 * a}, {0.07, 0.03, 0.01}};
  int accepted = 0;
  for (int room = 0; room < 4; ++room) {
    // Sonar, IR and laser, as the paper's short-term grids (the synthetic sonar has no
    // specular echoes).
    Scenario s;
    build(s, rng, true);
    for (int i = room; i < 8; i += 4) {
      // Odometry believes the grid started at `initial`; the truth is s.origin.
      const hal::Pose2 initial{s.origin.x + errors[i][0], s.origin.y + errors[i][1],
                               hal::wrap_angle(s.origin.theta + errors[i][2])};
      const RegistrationResult r = run(reg, s.short_term, s.room, initial, 1 << 20);
      INFO("room " << room << " error " << i << ": " << to_string(r.status) << " score " << r.score
                   << " margin " << r.margin << " agreement " << r.agreement);
      CHECK(std::abs(r.found.x - s.origin.x) <= kRes);
      CHECK(std::abs(r.found.y - s.origin.y) <= kRes);
      CHECK(std::abs(hal::wrap_angle(r.found.theta - s.origin.theta)) <= hal::deg_to_rad(0.5));
      // The correction carries the odometry origin onto the found one.
      const hal::Pose2 c = r.correction * initial;
      CHECK(std::abs(c.x - r.found.x) < 1e-9);
      CHECK(std::abs(c.y - r.found.y) < 1e-9);
    }
  }
  // The localizer's default grids (laser and IR, the turret scanning) pass the acceptance
  // thresholds for true offsets, and what they accept is right.
  for (int room = 0; room < 4; ++room) {
    Scenario s;
    build(s, rng);
    for (int i = room; i < 8; i += 4) {
      const hal::Pose2 initial{s.origin.x + errors[i][0], s.origin.y + errors[i][1],
                               hal::wrap_angle(s.origin.theta + errors[i][2])};
      const RegistrationResult r = run(reg, s.short_term, s.room, initial, 1 << 20);
      INFO("room " << room << " error " << i << ": " << to_string(r.status));
      if (!r.accepted()) continue;
      ++accepted;
      CHECK(std::abs(r.found.x - s.origin.x) <= kRes);
      CHECK(std::abs(r.found.y - s.origin.y) <= kRes);
      CHECK(std::abs(hal::wrap_angle(r.found.theta - s.origin.theta)) <= hal::deg_to_rad(1.0));
    }
  }
  CHECK(accepted >= 6);
}

TEST_CASE("an error beyond the paper's bounds is found within the recovery bounds", "[integration]") {
  hal::Rng rng(21);
  Registration reg(RegistrationOptions{});
  const double errors[][3] = {{0.33, -0.2, 3.5}, {-0.25, 0.3, -4.0}, {0.0, 0.38, 2.5}, {-0.3, -0.3, 5.0}};
  int recovered = 0;
  for (int i = 0; i < 4; ++i) {
    Scenario s;
    build(s, rng);
    const hal::Pose2 initial{s.origin.x + errors[i][0], s.origin.y + errors[i][1],
                             hal::wrap_angle(s.origin.theta + hal::deg_to_rad(errors[i][2]))};
    // The paper's +-6 in / +-2 deg cannot reach the truth from there.
    const RegistrationResult paper = run(reg, s.short_term, s.room, initial, 1 << 20);
    CHECK(!paper.recovery);
    CHECK(std::hypot(paper.found.x - s.origin.x, paper.found.y - s.origin.y) > 0.05);
    const RegistrationResult wide = run(reg, s.short_term, s.room, initial, 1 << 20, true);
    INFO("error " << i << ": " << to_string(wide.status) << " score " << wide.score);
    CHECK(wide.recovery);
    if (!wide.accepted()) continue;
    ++recovered;
    CHECK(std::abs(wide.found.x - s.origin.x) <= kRes);
    CHECK(std::abs(wide.found.y - s.origin.y) <= kRes);
    CHECK(std::abs(hal::wrap_angle(wide.found.theta - s.origin.theta)) <= hal::deg_to_rad(1.0));
  }
  CHECK(recovered >= 3);
}

TEST_CASE("in a corridor registration corrects across it and in heading, not along it",
          "[integration]") {
  // Two long walls and nothing across: sliding the short-term grid along the corridor changes
  // no score worth the name, so the offset found along it is noise. The profile finds that
  // axis flat; the registration corrects y and the heading and keeps the odometry's x.
  testing::Scene corridor;
  corridor.walls.push_back({{-7.0, -1.3}, {7.0, -1.3}});
  corridor.walls.push_back({{-7.0, 1.3}, {7.0, 1.3}});
  EvidenceGrid room;
  {
    const hal::RobotConfig robot = hal::io::default_robot_config();
    const SensorFuser fuser({}, robot);
    for (const hal::Pose2& v : {hal::Pose2{-3.0, 0, 0}, hal::Pose2{0, 0.2, 1.0}, hal::Pose2{3.0, -0.2, 2.0}})
      testing::sweep(room, fuser, hal::io::default_robot_config(), corridor, {}, v);
  }
  const hal::Pose2 origin{-1.0, 0.1, -0.1};
  EvidenceGrid st;
  drive(st, corridor, origin);
  const hal::Pose2 initial{origin.x + 0.12, origin.y - 0.1, origin.theta + hal::deg_to_rad(1.5)};
  Registration reg(RegistrationOptions{});
  const RegistrationResult r = run(reg, st, room, initial, 1 << 30);
  INFO(to_string(r.status) << " score " << r.score << " deficits " << r.deficit_x << " / "
                           << r.deficit_y);
  REQUIRE(r.status == RegistrationStatus::kPartial);
  CHECK(r.accepted());
  CHECK(r.flat_x);
  CHECK(!r.flat_y);
  CHECK(r.deficit_y > 10 * std::max(r.deficit_x, 1));
  CHECK(r.found.x == Approx(initial.x).margin(1e-9));
  CHECK(std::abs(r.found.y - origin.y) <= kRes);
  CHECK(std::abs(hal::wrap_angle(r.found.theta - origin.theta)) <= hal::deg_to_rad(0.5));
  const hal::Pose2 c = r.correction * initial;
  CHECK(std::abs(c.y - r.found.y) < 1e-9);

  // Without partial corrections the same match is ambiguous, and without the profile the
  // climb's neighbours decide as before.
  RegistrationOptions whole;
  whole.partial_corrections = false;
  Registration strict(whole);
  CHECK(run(strict, st, room, initial, 1 << 30).status == RegistrationStatus::kAmbiguous);
  RegistrationOptions none;
  none.profile_cells = 0;
  Registration plain(none);
  const RegistrationResult p = run(plain, st, room, initial, 1 << 30);
  CHECK(!p.flat_x);
  CHECK(p.deficit_x == 0);
  CHECK(p.evaluations < r.evaluations);
}

TEST_CASE("a higher peak a degree or two off the climb's answer makes the match ambiguous",
          "[integration]") {
  hal::Rng rng(31);
  int good_accepted = 0;
  for (int k = 0; k < 4; ++k) {
    Scenario s;
    build(s, rng);
    const hal::Pose2 initial{s.origin.x + 0.03, s.origin.y - 0.02,
                             hal::wrap_angle(s.origin.theta + hal::deg_to_rad(1.8))};
    // The right answer leads the turned samples ...
    Registration reg(RegistrationOptions{});
    const RegistrationResult good = run(reg, s.short_term, s.room, initial, 1 << 30);
    INFO("room " << k << ": " << to_string(good.status) << " turned lead " << good.turned_lead);
    if (good.accepted()) {
      ++good_accepted;
      CHECK(good.turned_lead >= 0);
      CHECK(std::abs(hal::wrap_angle(good.found.theta - s.origin.theta)) <= hal::deg_to_rad(0.5));
    }
    // ... while a climb that cannot turn (a rotation step and bound far below the error) stops
    // 1.8 deg off, where the turned samples find the better peak.
    RegistrationOptions stiff;
    stiff.climb.initial_step_rad = hal::deg_to_rad(0.02);
    stiff.climb.min_step_rad = hal::deg_to_rad(0.01);
    stiff.climb.max_rotation_rad = hal::deg_to_rad(0.05);
    stiff.climb.distinct_rotation_rad = hal::deg_to_rad(0.05);
    Registration held(stiff);
    const RegistrationResult r = run(held, s.short_term, s.room, initial, 1 << 30);
    INFO("stiff: " << to_string(r.status) << " turned lead " << r.turned_lead << " margin " << r.margin);
    CHECK(r.turned_lead < 0);
    CHECK(!r.accepted());
    // The turned samples cost 36 evaluations and change nothing else.
    stiff.turned_profile = false;
    Registration blind(stiff);
    const RegistrationResult b = run(blind, s.short_term, s.room, initial, 1 << 30);
    CHECK(b.evaluations == r.evaluations - 36);
    CHECK(b.found == r.found);
    CHECK(b.turned_lead == 0);
  }
  CHECK(good_accepted >= 3);
}

TEST_CASE("registration does not depend on how the job is sliced", "[integration]") {
  hal::Rng rng(8);
  Scenario s;
  build(s, rng);
  const hal::Pose2 initial = s.origin * hal::Pose2{0.08, -0.05, 0.02};
  Registration reg(RegistrationOptions{});
  const RegistrationResult whole = run(reg, s.short_term, s.room, initial, 1 << 30);
  // 256 work units: one evaluation per call.
  const RegistrationResult sliced = run(reg, s.short_term, s.room, initial, 256);
  CHECK(sliced.found == whole.found);
  CHECK(sliced.score == whole.score);
  CHECK(sliced.status == whole.status);
  CHECK(sliced.evaluations == whole.evaluations);
  // Seven evaluations per call: no call spends more, in the paper's bounds or the recovery's.
  for (const bool recovery : {false, true}) {
    const RegistrationResult one = run(reg, s.short_term, s.room, initial, 1 << 30, recovery);
    reg.start(s.short_term, s.room, initial, recovery);
    std::int64_t calls = 1;
    while (reg.step(7 * 256) != SearchStatus::kDone) ++calls;
    CHECK(reg.result().found == one.found);
    CHECK(reg.result().evaluations == one.evaluations);
    CHECK(7 * calls >= one.evaluations);
    CHECK(7 * (calls - 1) < one.evaluations);  // and each call but the last used its budget
  }
  // A budget below one evaluation's cost makes no progress and never overruns.
  reg.start(s.short_term, s.room, initial);
  CHECK(reg.step(255) == SearchStatus::kRunning);
}

TEST_CASE("unknown cells never score in registration", "[integration]") {
  hal::Rng rng(9);
  Scenario s;
  build(s, rng);
  const hal::Pose2 initial = s.origin * hal::Pose2{0.1, 0.05, -0.02};
  Registration reg(RegistrationOptions{});
  const RegistrationResult r = run(reg, s.short_term, s.room, initial, 1 << 30);
  const auto t = controller::match::from_pose(r.found, kRes);
  using controller::match::Metric;
  using controller::match::reference_score;
  // Change every room cell that lies under an unknown (or outside) short-term cell at the
  // found transform, through the matcher's own cell mapping: the known-only score and the
  // known overlap must not move, while the place-recognition metric, which scores unknown
  // against unknown, does.
  EvidenceGrid room(s.room.options());
  room.copy_from(s.room);
  const controller::match::Rotation rot(t.theta);
  int changed = 0;
  for (int y = 0; y < room.height(); ++y)
    for (int x = 0; x < room.width(); ++x) {
      int sx = 0, sy = 0;
      const bool inside = controller::match::source_cell(
          rot, x + 0.5 - 0.5 * room.width() - t.x, y + 0.5 - 0.5 * room.height() - t.y,
          s.short_term.width(), s.short_term.height(), sx, sy);
      if (inside && s.short_term.state(sx, sy) != CellState::kUnknown) continue;
      const CellState was = room.state(x, y);
      room.set_log_odds(x, y, was == CellState::kOccupied ? -150 : 200);  // flip or invent
      ++changed;
    }
  REQUIRE(changed > 1000);
  CHECK(reference_score(s.short_term, room, t, Metric::kKnownOnly) == r.score);
  CHECK(reference_score(s.short_term, room, t, Metric::kKnownOnly) ==
        reference_score(s.short_term, s.room, t, Metric::kKnownOnly));
  int overlap = 0, occupied = 0, occupied_overlap = 0;
  controller::localization::known_overlap(s.short_term, room, t, &overlap, &occupied, &occupied_overlap);
  CHECK(overlap == r.overlap);
  CHECK(occupied == r.occupied_agreement);
  CHECK(reference_score(s.short_term, room, t, Metric::kThreeState) !=
        reference_score(s.short_term, s.room, t, Metric::kThreeState));
}

TEST_CASE("a wrong-room grid or a featureless grid is rejected, not applied", "[integration]") {
  hal::Rng rng(13);
  Registration reg(RegistrationOptions{});
  int wrong_rejected = 0;
  for (int k = 0; k < 4; ++k) {
    Scenario a, b;
    build(a, rng);
    build(b, rng);
    // a's short-term grid against b's room grid, from where a's grid really started.
    const RegistrationResult r = run(reg, a.short_term, b.room, a.origin, 1 << 30);
    INFO(to_string(r.status) << " score " << r.score << " agreement " << r.agreement
                             << " occupied " << r.occupied_agreement);
    wrong_rejected += !r.accepted();
  }
  CHECK(wrong_rejected == 4);

  // A robot driving through open space far from any wall sees free space only.
  Scenario s;
  build(s, rng);
  EvidenceGrid open;
  drive(open, testing::Scene{}, s.origin);
  REQUIRE(open.count(CellState::kFree) > 100);
  const RegistrationResult r = run(reg, open, s.room, s.origin, 1 << 30);
  CHECK(r.status == RegistrationStatus::kFeatureless);
  CHECK(!r.accepted());
  CHECK(r.evaluations == 0);  // nothing to register: no search spent
}

TEST_CASE("map adaptation lets a lasting change in and washes a passing one out", "[unit]") {
  const MapAdaptationOptions o;
  EvidenceGrid room, seen_free, seen_person;
  for (int y = 60; y < 68; ++y)
    for (int x = 60; x < 68; ++x) {
      room.set_log_odds(x, y, 300);        // a table in the taught map ...
      seen_free.set_log_odds(x, y, -200);  // ... that has gone
    }
  const controller::match::CellTransform identity{};
  // One pass, or two, do not remove it.
  CHECK(adapt_room_grid(room, seen_free, identity, o) == 64);
  adapt_room_grid(room, seen_free, identity, o);
  CHECK(room.state(63, 63) == CellState::kOccupied);
  // A change seen over several passes does.
  for (int pass = 0; pass < 4; ++pass) adapt_room_grid(room, seen_free, identity, o);
  CHECK(room.state(63, 63) == CellState::kFree);
  // A person seen once where the map is sure of free space leaves the cell free, and the next
  // pass without the person makes it surer again.
  room.set_log_odds(40, 40, -200);
  seen_person.set_log_odds(40, 40, 350);
  adapt_room_grid(room, seen_person, identity, o);
  CHECK(room.state(40, 40) == CellState::kFree);
  const int after_person = room.log_odds(40, 40);
  EvidenceGrid seen_empty;
  seen_empty.set_log_odds(40, 40, -200);
  adapt_room_grid(room, seen_empty, identity, o);
  CHECK(room.log_odds(40, 40) < after_person);
  // Cells the short-term grid never sensed stay as they are.
  CHECK(room.state(10, 10) == CellState::kUnknown);
}

TEST_CASE("map adaptation changes a cell's state only after passes metres apart agree",
          "[unit]") {
  MapAdaptationOptions o;
  o.persist_passes = 3;  // the test counts three votes, 2 m apart
  REQUIRE(o.vote_spacing_m == 2.0);
  EvidenceGrid room, seen_person, seen_free;
  AdaptationMemory memory(room.width() * room.height());
  const controller::match::CellTransform identity{};
  room.set_log_odds(40, 40, -30);  // weakly free: one pass would otherwise make it occupied
  seen_person.set_log_odds(40, 40, 350);
  seen_free.set_log_odds(40, 40, -200);
  // A person standing there through overlapping short-term grids (started 0.8 m apart):
  // one vote per 2 m of travel, so three grids are not three votes.
  for (const double at : {10.0, 10.8, 11.6}) adapt_room_grid(room, seen_person, identity, o, &memory, at);
  CHECK(room.state(40, 40) == CellState::kFree);
  CHECK(memory.votes(40 * room.width() + 40) == 1);
  // A pass without the person agrees with the map and clears the vote.
  adapt_room_grid(room, seen_free, identity, o, &memory, 13.0);
  CHECK(memory.votes(40 * room.width() + 40) == 0);
  CHECK(room.state(40, 40) == CellState::kFree);
  // Something that stays, seen in passes 2 m apart: the cell moves towards the prior freely
  // (at 20 m), but each pass that would carry it across is a vote (22, 24 m), and the third
  // vote (26 m) changes its state.
  const int cell = 40 * room.width() + 40;
  adapt_room_grid(room, seen_person, identity, o, &memory, 20.0);
  CHECK(memory.votes(cell) == 0);
  adapt_room_grid(room, seen_person, identity, o, &memory, 22.0);
  adapt_room_grid(room, seen_person, identity, o, &memory, 24.0);
  CHECK(room.state(40, 40) == CellState::kFree);
  CHECK(memory.votes(cell) == 2);
  adapt_room_grid(room, seen_person, identity, o, &memory, 26.0);
  CHECK(room.state(40, 40) == CellState::kOccupied);
  // Cells the taught map never sensed stay unknown by default; when the map may extend, they
  // need the votes too before they become known.
  EvidenceGrid seen_new;
  seen_new.set_log_odds(90, 90, -200);
  for (const double at : {30.0, 32.0, 34.0}) adapt_room_grid(room, seen_new, identity, o, &memory, at);
  CHECK(room.state(90, 90) == CellState::kUnknown);
  o.extend_into_unknown = true;
  adapt_room_grid(room, seen_new, identity, o, &memory, 40.0);
  adapt_room_grid(room, seen_new, identity, o, &memory, 42.0);
  CHECK(room.state(90, 90) == CellState::kUnknown);
  adapt_room_grid(room, seen_new, identity, o, &memory, 44.0);
  CHECK(room.state(90, 90) == CellState::kFree);
}

TEST_CASE("map adaptation leaves a wall alone that the short-term grid sees a cell or two off",
          "[unit]") {
  // The taught wall lies on row 50; the short-term grids see it on row 52 (a wall face on a
  // cell boundary, grazing rays clearing the cell in front of it, a registration a fraction of
  // a cell off) and free space over row 50. Nothing moved: the wall must stay where it is.
  EvidenceGrid room, seen;
  for (int x = 30; x < 90; ++x) {
    room.set_log_odds(x, 50, 300);
    for (int y = 40; y < 50; ++y) room.set_log_odds(x, y, -200);
    seen.set_log_odds(x, 52, 300);
    for (int y = 40; y < 52; ++y) seen.set_log_odds(x, y, -200);
  }
  const controller::match::CellTransform identity{};
  auto passes = [&](const MapAdaptationOptions& o) {
    EvidenceGrid g;
    g.copy_from(room);
    AdaptationMemory memory(g.width() * g.height());
    for (int k = 0; k < 10; ++k) adapt_room_grid(g, seen, identity, o, &memory, 3.0 * k);
    int wall = 0;
    for (int x = 30; x < 90; ++x) wall += g.state(x, 50) == CellState::kOccupied;
    return wall;
  };
  const MapAdaptationOptions o;
  REQUIRE(o.edge_cells == 2);
  CHECK(passes(o) == 60);
  // One cell of margin is not enough: the wall is erased in ten passes.
  MapAdaptationOptions narrow;
  narrow.edge_cells = 1;
  CHECK(passes(narrow) == 0);
}

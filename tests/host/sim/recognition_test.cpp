#include <catch2/catch.hpp>

#include <limits>

#include "controller/recognition/recognizer.hpp"
#include "host/map_database.hpp"
#include "host/sim/teaching.hpp"
#include "tests/support/controller_rig.hpp"
#include "tests/support/temp_dir.hpp"

using namespace magellan;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;
using controller::core::Recognized;
using controller::map::PlaceId;
using controller::map::RoomId;
using controller::recognition::RecognitionStatus;

TEST_CASE("a taught world recognizes the place it is put at in any heading", "[integration]") {
  test::Rig rig("ncarai", 7);
  rig.teach();
  REQUIRE(rig.ctl.map().place_count() == 6);
  for (const hal::sim::Place& p : rig.sim.world().places) {
    // 0.3 m off the centre, facing 100 degrees away from the place's heading.
    const Recognized r = rig.recognize_at(p.pose * hal::Pose2{0.2, -0.22, hal::deg_to_rad(100)});
    CHECK(r.result.status == RecognitionStatus::kRecognized);
    REQUIRE(r.result.place.valid());
    CHECK(r.place_name == p.name);
    const hal::Pose2 t = rig.truth_in(p.room);
    CHECK(std::hypot(r.pose.x - t.x, r.pose.y - t.y) < 0.15);
    CHECK(std::abs(hal::wrap_angle(r.pose.theta - t.theta)) < hal::deg_to_rad(3.0));
  }
}

TEST_CASE("recognition gives identical results at 1 or 7 or unlimited work per slice", "[integration]") {
  test::Rig rig("stanford", 3);
  rig.teach();
  const hal::sim::Place& p = rig.sim.world().places[2];
  rig.recognize_at(p.pose * hal::Pose2{-0.3, 0.1, hal::deg_to_rad(-140)});

  auto run = [&](std::int64_t budget, int* slices) {
    controller::recognition::Recognizer r(ControllerOptions{}.recognition, 32, 128, 128);
    r.start(rig.ctl.recognition_grid(), rig.ctl.map(), std::nullopt);
    *slices = 0;
    while (r.step(budget) != controller::match::SearchStatus::kDone) ++*slices;
    return r.result();
  };
  int s1 = 0, s7 = 0, sn = 0;
  const auto a = run(1, &s1);
  const auto b = run(7, &s7);
  const auto c = run(std::numeric_limits<std::int64_t>::max() / 4, &sn);
  CHECK(s1 > s7);
  CHECK(s7 > sn);
  for (const auto* r : {&b, &c}) {
    CHECK(r->status == a.status);
    CHECK(r->place == a.place);
    CHECK(r->score == a.score);
    CHECK(r->margin == a.margin);
    CHECK(r->pose_in_room == a.pose_in_room);
  }
  CHECK(a.status != RecognitionStatus::kUnknown);
  CHECK(a.place == PlaceId(2));
}

TEST_CASE("a heading prior searches only its window and agrees with the search over 360 deg",
          "[integration]") {
  test::Rig rig("stanford", 5);
  rig.teach();
  const controller::recognition::RecognizerOptions options = ControllerOptions{}.recognition;
  int compared = 0;
  for (const int place : {0, 1, 3, 6}) {
    const hal::sim::Place& p = rig.sim.world().places[static_cast<std::size_t>(place)];
    // 4 deg off the place's heading, as the paper's robot could be.
    rig.recognize_at(p.pose * hal::Pose2{0.2, -0.15, hal::deg_to_rad(4.0)});
    controller::recognition::Recognizer global(options, 32, 128, 128), prior(options, 32, 128, 128);
    global.start(rig.ctl.recognition_grid(), rig.ctl.map(), std::nullopt);
    prior.start(rig.ctl.recognition_grid(), rig.ctl.map(), 0.0);
    while (global.step(1 << 20) != controller::match::SearchStatus::kDone) {
    }
    while (prior.step(1 << 20) != controller::match::SearchStatus::kDone) {
    }
    const auto& g = global.result();
    const auto& w = prior.result();
    INFO("place " << p.name);
    CHECK(w.place == PlaceId(place));
    // The same answer as over 360 deg when that answer lies in the window (it is the right
    // place at the right heading); a sweep whose best over 360 deg is elsewhere says nothing
    // of the window.
    if (g.place != PlaceId(place)) continue;
    ++compared;
    CHECK(w.place == g.place);
    // The same answer, the window holding the true heading, for a fraction of the work
    // (13 rotated copies instead of 360 among it).
    CHECK(w.pose_in_room == g.pose_in_room);
    CHECK(w.score == g.score);
    CHECK(std::abs(hal::wrap_angle(w.pose_in_place.theta)) <= options.prior_window_rad + 1e-9);
    CHECK(w.evaluations * 2 < g.evaluations);
  }
  CHECK(compared >= 3);
}

TEST_CASE("a map loaded from the database recognizes exactly as the map taught in memory", "[integration]") {
  const test::TempDir dir;
  const std::string db = dir.file("reload.db");
  const hal::Pose2 offset{0.25, 0.3, hal::deg_to_rad(-75)};
  const host::RunInfo run{"ncarai", 11, "test"};

  // A: teach, storing each grid as its event comes, then recognize at each place.
  test::Rig a("ncarai", 11);
  {
    host::TeachingWriter writer(db, false, run);
    int persisted = 0;
    a.teach([&](const Event& e) {
      writer.on_event(e, a.ctl);
      persisted += e.type() == EventType::kPlaceTaught;
      // Each place is in the database as soon as its event has been handled.
      if (e.type() == EventType::kPlaceTaught) CHECK(host::has_taught_map(db));
    });
    CHECK(persisted == 6);
    writer.finish(a.ctl);
  }
  CHECK_THROWS_WITH(host::TeachingWriter(db, false, run), Catch::Contains("--replace"));
  CHECK_THROWS_WITH(host::save_taught_map(db, false, run, a.ctl), Catch::Contains("--replace"));
  std::vector<Recognized> in_memory;
  for (const hal::sim::Place& p : a.sim.world().places) in_memory.push_back(a.recognize_at(p.pose * offset));

  // B: the same simulated history, but recognition by a controller whose map came from the
  // database.
  test::Rig b("ncarai", 11);
  {
    controller::core::Controller teacher(b.sim.config(), ControllerOptions{});
    host::RunLoop loop(b.sim, teacher);
    const host::sim::TeachReport r = host::sim::teach_world(b.sim, loop, nullptr);
    host::sim::apply_network(loop, r, nullptr);
  }
  REQUIRE(host::load_taught_map(db, host::sim::expectation_of(b.sim.world()), b.ctl));
  // The same rooms, places, poses, grids and links (the store lists places by name, so the
  // indices may differ).
  const controller::map::WorldMap& ma = a.ctl.map();
  const controller::map::WorldMap& mb = b.ctl.map();
  REQUIRE(mb.place_count() == ma.place_count());
  REQUIRE(mb.room_count() == ma.room_count());
  CHECK(mb.link_count() == ma.link_count());
  for (const PlaceId k : controller::map::places(ma)) {
    const auto& pa = ma.place(k);
    const PlaceId kb = mb.find_place(pa.name.view());
    REQUIRE(kb.valid());
    const auto& pb = mb.place(kb);
    CHECK(pb.pose_in_room == pa.pose_in_room);
    CHECK(pb.grid.state_hash() == pa.grid.state_hash());
    CHECK(mb.room(pb.room).name == ma.room(pa.room).name);
  }
  for (const RoomId k : controller::map::rooms(ma)) {
    const RoomId kb = mb.find_room(ma.room(k).name.view());
    REQUIRE(kb.valid());
    CHECK(mb.room(kb).grid.state_hash() == ma.room(k).grid.state_hash());
  }
  std::size_t i = 0;
  for (const hal::sim::Place& p : b.sim.world().places) {
    const Recognized r = b.recognize_at(p.pose * offset);
    CHECK(r.place_name == in_memory[i].place_name);
    CHECK(r.result.status == in_memory[i].result.status);
    CHECK(r.result.score == in_memory[i].result.score);
    CHECK(r.result.margin == in_memory[i].result.margin);
    CHECK(r.pose == in_memory[i].pose);
    ++i;
  }
  // Another world's map is refused.
  controller::core::Controller c(b.sim.config(), ControllerOptions{});
  CHECK_THROWS_WITH(host::load_taught_map(db, host::sim::expectation_of(hal::sim::load_world("stanford")), c),
                    Catch::Contains("another world"));
}

#include <catch2/catch.hpp>

#include <filesystem>
#include <limits>
#include <unistd.h>

#include "controller/app/map_db.hpp"
#include "controller/app/teaching.hpp"
#include "controller/recognition/recognizer.hpp"

using namespace magellan;
using controller::core::Command;
using controller::core::CommandType;
using controller::core::Controller;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;

namespace {

sim::Simulator make_sim(const char* world, std::uint64_t seed) {
  return sim::Simulator(sim::load_world(world), hal::default_robot_config(), sim::default_sim_config(), seed);
}

// Puts the robot down near a place and runs one recognition; returns the kRecognized event.
Event recognize_at(sim::Simulator& sim, Controller& ctl, app::Host& host, const hal::Pose2& truth) {
  app::put_down(sim, truth);
  Command c;
  c.type = CommandType::kRecognize;
  c.id = 99;
  ctl.submit(c);
  Event result;
  bool done = false;
  app::run_until(host, [&] { return done; }, 20000, [&](const Event& e) {
    if (e.type == EventType::kRecognized) {
      result = e;
      done = true;
    }
  });
  REQUIRE(done);
  return result;
}

std::string temp_db(const char* tag) {
  return (std::filesystem::temp_directory_path() /
          ("magellan_test_" + std::string(tag) + "_" + std::to_string(getpid()) + ".db"))
      .string();
}

}  // namespace

TEST_CASE("a taught world recognizes the place it is put at in any heading", "[integration]") {
  auto sim = make_sim("ncarai", 7);
  Controller ctl(sim.config(), ControllerOptions{});
  app::Host host(sim, ctl);
  app::teach_world(sim, ctl, host, nullptr);
  REQUIRE(ctl.map().place_count() == 6);
  for (const sim::Place& p : sim.world().places) {
    // 0.3 m off the centre, facing 100 degrees away from the place's heading.
    const hal::Pose2 truth = p.pose * hal::Pose2{0.2, -0.22, hal::deg_to_rad(100)};
    const Event e = recognize_at(sim, ctl, host, truth);
    CHECK(e.status == static_cast<int>(controller::recognition::RecognitionStatus::kRecognized));
    REQUIRE(e.place >= 0);
    CHECK(sim.world().places[static_cast<std::size_t>(e.place)].name == p.name);
    const hal::Pose2 t = app::to_room_frame(sim.world(), p.room, sim.truth().pose);
    CHECK(std::hypot(e.pose.x - t.x, e.pose.y - t.y) < 0.15);
    CHECK(std::abs(hal::wrap_angle(e.pose.theta - t.theta)) < hal::deg_to_rad(3.0));
  }
}

TEST_CASE("recognition gives identical results at 1 or 7 or unlimited work per slice", "[integration]") {
  auto sim = make_sim("stanford", 3);
  Controller ctl(sim.config(), ControllerOptions{});
  app::Host host(sim, ctl);
  app::teach_world(sim, ctl, host, nullptr);
  const sim::Place& p = sim.world().places[2];
  recognize_at(sim, ctl, host, p.pose * hal::Pose2{-0.3, 0.1, hal::deg_to_rad(-140)});

  auto run = [&](std::int64_t budget, int* slices) {
    controller::recognition::Recognizer r(ControllerOptions{}.recognition, 32, 128, 128);
    r.start(ctl.recognition_grid(), ctl.map(), std::nullopt);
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
  CHECK(a.status == controller::recognition::RecognitionStatus::kRecognized);
  CHECK(a.place == 2);
}

TEST_CASE("a heading prior searches only its window and agrees with the search over 360 deg",
          "[integration]") {
  auto sim = make_sim("stanford", 5);
  Controller ctl(sim.config(), ControllerOptions{});
  app::Host host(sim, ctl);
  app::teach_world(sim, ctl, host, nullptr);
  const controller::recognition::RecognizerOptions options = ControllerOptions{}.recognition;
  for (const int place : {0, 3, 6}) {
    const sim::Place& p = sim.world().places[static_cast<std::size_t>(place)];
    // 4 deg off the place's heading, as the paper's robot could be.
    recognize_at(sim, ctl, host, p.pose * hal::Pose2{0.2, -0.15, hal::deg_to_rad(4.0)});
    controller::recognition::Recognizer global(options, 32, 128, 128), prior(options, 32, 128, 128);
    global.start(ctl.recognition_grid(), ctl.map(), std::nullopt);
    prior.start(ctl.recognition_grid(), ctl.map(), 0.0);
    while (global.step(1 << 20) != controller::match::SearchStatus::kDone) {
    }
    while (prior.step(1 << 20) != controller::match::SearchStatus::kDone) {
    }
    const auto& g = global.result();
    const auto& w = prior.result();
    INFO("place " << p.name);
    CHECK(w.status == controller::recognition::RecognitionStatus::kRecognized);
    CHECK(w.place == place);
    CHECK(w.place == g.place);
    // The same answer, the window holding the true heading, for a fraction of the work
    // (13 rotated copies instead of 360 among it).
    CHECK(w.pose_in_room == g.pose_in_room);
    CHECK(w.score == g.score);
    CHECK(std::abs(hal::wrap_angle(w.pose_in_place.theta)) <= options.prior_window_rad + 1e-9);
    CHECK(w.evaluations * 2 < g.evaluations);
  }
}

TEST_CASE("a map loaded from the database recognizes exactly as the map taught in memory", "[integration]") {
  const std::string db = temp_db("reload");
  std::filesystem::remove(db);
  const hal::Pose2 offset{0.25, 0.3, hal::deg_to_rad(-75)};

  // A: teach, storing each grid as its event comes, then recognize at each place.
  auto sim_a = make_sim("ncarai", 11);
  Controller a(sim_a.config(), ControllerOptions{});
  app::Host host_a(sim_a, a);
  {
    app::TeachingWriter writer(db, false, sim_a.world(), 11, "test");
    int persisted = 0;
    app::teach_world(sim_a, a, host_a, nullptr, [&](const Event& e) {
      writer.on_event(e, a);
      persisted += e.type == EventType::kPlaceTaught;
      // Each place is in the database as soon as its event has been handled.
      if (e.type == EventType::kPlaceTaught) CHECK(app::has_taught_map(db));
    });
    CHECK(persisted == 6);
    writer.finish(a);
  }
  CHECK_THROWS_WITH(app::TeachingWriter(db, false, sim_a.world(), 11, "test"), Catch::Contains("--replace"));
  CHECK_THROWS_WITH(app::save_taught_map(db, false, sim_a.world(), 11, "test", a),
                    Catch::Contains("--replace"));
  std::vector<Event> in_memory;
  for (const sim::Place& p : sim_a.world().places)
    in_memory.push_back(recognize_at(sim_a, a, host_a, p.pose * offset));

  // B: the same simulated history, but recognition by a controller whose map came from the
  // database.
  auto sim_b = make_sim("ncarai", 11);
  Controller teacher(sim_b.config(), ControllerOptions{});
  app::Host host_t(sim_b, teacher);
  app::teach_world(sim_b, teacher, host_t, nullptr);
  Controller b(sim_b.config(), ControllerOptions{});
  REQUIRE(app::load_taught_map(db, sim_b.world(), b));
  // The same rooms, places, poses, grids and links (the store lists places by name, so the
  // indices may differ).
  REQUIRE(b.map().place_count() == a.map().place_count());
  REQUIRE(b.map().room_count() == a.map().room_count());
  CHECK(b.map().link_count() == a.map().link_count());
  for (int k = 0; k < a.map().place_count(); ++k) {
    const auto& pa = a.map().place(k);
    const int kb = b.map().find_place(pa.name.view());
    REQUIRE(kb >= 0);
    const auto& pb = b.map().place(kb);
    CHECK(pb.pose_in_room == pa.pose_in_room);
    CHECK(pb.grid.state_hash() == pa.grid.state_hash());
    CHECK(b.map().room(pb.room).name == a.map().room(pa.room).name);
  }
  for (int k = 0; k < a.map().room_count(); ++k) {
    const int kb = b.map().find_room(a.map().room(k).name.view());
    REQUIRE(kb >= 0);
    CHECK(b.map().room(kb).grid.state_hash() == a.map().room(k).grid.state_hash());
  }
  app::Host host_b(sim_b, b);
  std::size_t i = 0;
  for (const sim::Place& p : sim_b.world().places) {
    const Event e = recognize_at(sim_b, b, host_b, p.pose * offset);
    CHECK(e.name == in_memory[i].name);
    CHECK(e.status == in_memory[i].status);
    CHECK(e.score == in_memory[i].score);
    CHECK(e.margin == in_memory[i].margin);
    CHECK(e.pose == in_memory[i].pose);
    ++i;
  }
  // Another world's map is refused.
  Controller c(sim_b.config(), ControllerOptions{});
  CHECK_THROWS_WITH(app::load_taught_map(db, sim::load_world("stanford"), c), Catch::Contains("another world"));
  std::filesystem::remove(db);
  std::filesystem::remove(db + "-wal");
  std::filesystem::remove(db + "-shm");
}

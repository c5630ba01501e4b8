#include <catch2/catch.hpp>

#include "controller/app/map_db.hpp"
#include "controller/app/teaching.hpp"
#include "storage/database.hpp"
#include "storage/run_store.hpp"
#include "tests/storage/storage_test_util.hpp"

using namespace magellan;
using controller::core::Command;
using controller::core::CommandType;
using controller::core::Controller;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;

TEST_CASE("room grids adapted while driving are written back to the database and load again",
          "[integration]") {
  const storage::test::TempDir dir;  // removed, database and all, however the test ends
  const std::string db = dir.file("adapt.db");
  sim::Simulator sim(sim::load_world("ncarai"), hal::default_robot_config(), sim::default_sim_config(), 4);
  {
    Controller teacher(sim.config(), ControllerOptions{});
    app::Host host(sim, teacher);
    app::teach_world(sim, teacher, host, nullptr);
    app::save_taught_map(db, false, sim.world(), 4, "test", teacher);
  }
  Controller taught(sim.config(), ControllerOptions{});
  REQUIRE(app::load_taught_map(db, sim.world(), taught));

  ControllerOptions o;
  o.localization.adapt_map = true;
  Controller ctl(sim.config(), o);
  REQUIRE(app::load_taught_map(db, sim.world(), ctl));
  app::Host host(sim, ctl);
  // Back and forth in the library from the start.
  const sim::Room& library = *sim.world().find_room("library");
  app::put_down(sim, sim.world().start);
  Command set;
  set.type = CommandType::kSetPose;
  set.pose = library.frame.inverse() * sim.world().start;
  set.name = controller::core::Name("library");
  ctl.submit(set);
  const hal::Vec2 legs[] = {library.frame.inverse().apply({5.2, 8.6}), library.frame.inverse().apply({5.2, 2.2})};
  std::uint32_t id = 0;
  auto go = [&] {
    Command c;
    c.type = CommandType::kGoToPose;
    const hal::Vec2 p = legs[id % 2];
    c.pose = {p.x, p.y, 0.0};
    c.id = ++id;
    ctl.submit(c);
  };
  go();
  for (int t = 0; t < 4000; ++t)
    host.step([&](const Event& e) {
      if (e.type == EventType::kGoalReached || e.type == EventType::kGoalFailed) go();
    });
  REQUIRE(ctl.localizer().stats().accepted > 5);
  REQUIRE(ctl.localizer().stats().adapted_cells > 0);

  app::save_room_grids(db, sim.world(), 4, "localize --adapt on", ctl);
  Controller reloaded(sim.config(), ControllerOptions{});
  REQUIRE(app::load_taught_map(db, sim.world(), reloaded));
  int changed = 0;
  for (int i = 0; i < ctl.map().room_count(); ++i) {
    const auto& room = ctl.map().room(i);
    const int k = reloaded.map().find_room(room.name.view());
    REQUIRE(k >= 0);
    CHECK(reloaded.map().room(k).grid.state_hash() == room.grid.state_hash());
    const int j = taught.map().find_room(room.name.view());
    changed += taught.map().room(j).grid.state_hash() != room.grid.state_hash();
  }
  CHECK(changed >= 1);  // the library's grid took in what the drives saw
  // The run that adapted the map is on record, after the teaching run.
  storage::Database d(db, storage::OpenMode::kReadOnly);
  const auto runs = storage::RunStore(d).read_runs();
  REQUIRE(runs.size() == 2);
  CHECK(runs.back().options == "localize --adapt on");
}

#include <catch2/catch.hpp>

#include "host/map_database.hpp"
#include "host/sim/teaching.hpp"
#include "storage/database.hpp"
#include "storage/run_store.hpp"
#include "tests/support/controller_rig.hpp"
#include "tests/support/temp_dir.hpp"

using namespace magellan;
namespace command = controller::core::command;
using controller::core::Controller;
using controller::core::ControllerOptions;
using controller::core::EventType;
using controller::map::RoomId;

TEST_CASE("room grids adapted while driving are written back to the database and load again",
          "[integration]") {
  const test::TempDir dir;  // removed, database and all, however the test ends
  const std::string db = dir.file("adapt.db");
  ControllerOptions o;
  o.localization.adapt_map = true;
  test::Rig rig("ncarai", 4, o);
  const host::MapExpectation ncarai = host::sim::expectation_of(rig.sim.world());
  {
    Controller teacher(rig.sim.config(), ControllerOptions{});
    host::RunLoop loop(rig.sim, teacher);
    const host::sim::TeachReport r = host::sim::teach_world(rig.sim, loop, nullptr);
    host::sim::apply_network(loop, r, nullptr);
    host::save_taught_map(db, false, {"ncarai", 4, "test"}, teacher);
  }
  Controller taught(rig.sim.config(), ControllerOptions{});
  REQUIRE(host::load_taught_map(db, ncarai, taught));
  std::int64_t generation = -1;
  REQUIRE(host::load_taught_map(db, ncarai, rig.ctl, &generation));
  // Back and forth in the library from the start.
  host::sim::put_down(rig.sim, rig.sim.world().start);
  rig.submit(command::set_pose(rig.in_room("library", rig.sim.world().start), "library"));
  const hal::Vec2 legs[] = {rig.in_room("library", {5.2, 8.6, 0}).translation(),
                            rig.in_room("library", {5.2, 2.2, 0}).translation()};
  std::uint32_t id = 0;
  auto go = [&] {
    const hal::Vec2 p = legs[id % 2];
    rig.submit(command::go_to({p.x, p.y, 0.0}, false, ++id));
  };
  go();
  rig.step(4000, [&](const controller::core::Event& e) {
    if (e.type() == EventType::kGoalReached || e.type() == EventType::kGoalFailed) go();
  });
  const Controller& ctl = rig.ctl;
  REQUIRE(ctl.localizer().stats().accepted > 5);
  REQUIRE(ctl.localizer().stats().adapted_cells > 0);

  host::save_room_grids(db, {"ncarai", 4, "localize --adapt on"}, ctl, generation);
  Controller reloaded(rig.sim.config(), ControllerOptions{});
  REQUIRE(host::load_taught_map(db, ncarai, reloaded));
  int changed = 0;
  for (const RoomId i : controller::map::rooms(ctl.map())) {
    const auto& room = ctl.map().room(i);
    const RoomId k = reloaded.map().find_room(room.name.view());
    REQUIRE(k.valid());
    CHECK(reloaded.map().room(k).grid.state_hash() == room.grid.state_hash());
    const RoomId j = taught.map().find_room(room.name.view());
    changed += taught.map().room(j).grid.state_hash() != room.grid.state_hash();
  }
  CHECK(changed >= 1);  // the library's grid took in what the drives saw
  // The run that adapted the map is on record, after the teaching run.
  storage::Database d(db, storage::OpenMode::kReadOnly);
  const auto runs = storage::RunStore(d).read_runs();
  REQUIRE(runs.size() == 2);
  CHECK(runs.back().options == "localize --adapt on");
}

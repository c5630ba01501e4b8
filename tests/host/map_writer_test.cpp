#include <catch2/catch.hpp>

#include "host/map_writer.hpp"
#include "host/sim/teaching.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "tests/support/controller_rig.hpp"
#include "tests/support/temp_dir.hpp"

using namespace magellan;
namespace command = controller::core::command;
using controller::core::Controller;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;

namespace {

// Tells the controller the pose at a world place (as an operator who measured it) and teaches
// the place there, every event going to the writer.
void teach_at(test::Rig& rig, host::MapWriter& writer, const std::string& place) {
  const hal::sim::Place& p = *rig.sim.world().find_place(place);
  host::sim::put_down(rig.sim, p.pose);
  rig.submit(command::set_pose(rig.in_room(p.room, p.pose), p.room));
  rig.submit(command::teach_place(place, p.room));
  const auto persist = [&](const Event& e) { writer.on_event(e, rig.ctl); };
  REQUIRE(rig.run_until([&] { return rig.ctl.map().find_place(place).valid(); }, 3000, persist));
}

}  // namespace

TEST_CASE("what an operator teaches over a loaded map is in the file after each event, and removals stay",
          "[integration]") {
  const test::TempDir dir;
  const std::string db = dir.file("console.db");
  test::Rig rig("ncarai", 5, host::sim::options_for(hal::sim::load_world("ncarai")));
  {
    host::MapWriter writer(db, {"ncarai", 5, "console"});
    teach_at(rig, writer, "library_south");
    teach_at(rig, writer, "library_north");
    // A room the file has not seen yet gets a transform before its first place.
    rig.submit(command::set_pose(rig.in_room("office", rig.sim.world().start), "office"));
    rig.submit(command::set_pose(rig.in_room("library", rig.sim.world().start), "library"));
    rig.submit(command::set_room_transform("library", "office", {1.0, 2.0, 0.5}));
    rig.submit(command::add_link("library_south", "library_north", 0.7));
    rig.step(2, [&](const Event& e) { writer.on_event(e, rig.ctl); });
    REQUIRE(rig.events.count(EventType::kLinkAdded) == 1);

    storage::Database file(db, storage::OpenMode::kReadOnly);
    storage::MapStore maps(file);
    CHECK(maps.place_names() == std::vector<std::string>{"library_north", "library_south"});
    CHECK(maps.room_names() == std::vector<std::string>{"library", "office"});
    const auto t = maps.read_transform("library", "office");
    REQUIRE(t);
    // The pose of the office's frame in the library's maps office coordinates into the library.
    const hal::Pose2 expected = hal::Pose2{1.0, 2.0, 0.5}.inverse();
    CHECK(t->from_to.x == Approx(expected.x));
    CHECK(t->from_to.theta == Approx(expected.theta));
    const auto link = storage::NetworkStore(file).read_link("library_south", "library_north");
    REQUIRE(link);
    CHECK(link->confidence == Approx(0.7));
    const auto stored = maps.read_place("library_north");
    REQUIRE(stored);
    const auto& taught = rig.ctl.map().place(rig.ctl.map().find_place("library_north"));
    CHECK(stored->pose_in_room == taught.pose_in_room);
  }
  // A second session on the same file keeps the map, and forgets what it is told to.
  host::MapWriter again(db, {"ncarai", 5, "console"});
  CHECK(again.remove_link("library_south", "library_north"));
  CHECK_FALSE(again.remove_link("library_south", "library_north"));
  CHECK(again.remove_place("library_south"));
  Controller reloaded(rig.sim.config(), host::sim::options_for(rig.sim.world()));
  REQUIRE(host::load_taught_map(db, {"ncarai", {}}, reloaded));
  CHECK(reloaded.map().place_count() == 1);
  CHECK(reloaded.map().find_place("library_north").valid());
  CHECK(reloaded.map().link_count() == 0);
  CHECK(reloaded.map().room_transform(reloaded.map().find_room("library"),
                                      reloaded.map().find_room("office")));
}

#include <catch2/catch.hpp>

#include <SQLiteCpp/Statement.h>

#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

int count(Database& db, const std::string& sql) {
  SQLite::Statement q(db.sql(), sql);
  q.executeStep();
  return q.getColumn(0).getInt();
}

MapRecord sample_map() {
  MapRecord m;
  m.rooms.push_back({"hall", "", test::sample_grid("room", 128, 128, 1)});
  m.rooms.push_back({"lab", "site/lab", test::sample_grid("room", 128, 128, 2)});
  m.places.push_back({"desk", "lab", {1.25, -0.5, 1.0}, test::sample_grid("place", 128, 128, 3)});
  m.places.push_back({"door", "hall", {-2.0, 3.5, -3.0}, test::sample_grid("place", 128, 128, 4)});
  m.places.push_back({"sink", "lab", {0.0, 0.0, 0.0}, test::sample_grid("place", 64, 32, 5)});
  m.transforms.push_back({"hall", "lab", {4.0, -1.0, 0.25}});
  return m;
}

TEST_CASE("map records read back identical, cell for cell", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("map.db");
  MapRecord written = sample_map();
  {
    Database db(path, OpenMode::kReadWrite);
    MapStore maps(db);
    CHECK_FALSE(maps.has_map());
    Batch batch(db);
    for (const auto& r : written.rooms) maps.write_room(r);
    for (const auto& p : written.places) maps.write_place(p);
    for (const auto& t : written.transforms) maps.write_transform(t);
    batch.commit();
  }
  Database db(path, OpenMode::kReadOnly);
  MapStore maps(db);
  CHECK(maps.has_map());
  written.rooms[0].frame = "room/hall";  // the default frame id
  const MapRecord read = maps.read_all();
  CHECK(read.rooms == written.rooms);
  CHECK(read.places == written.places);
  CHECK(read.transforms == written.transforms);
  CHECK(maps.place_names("lab") == std::vector<std::string>{"desk", "sink"});
  CHECK(maps.place_names() == std::vector<std::string>{"desk", "door", "sink"});
  CHECK_FALSE(maps.read_room("kitchen"));
  CHECK_FALSE(maps.read_place("kitchen"));

  // The inverse direction is derived from the stored one.
  const auto back = maps.read_transform("lab", "hall");
  REQUIRE(back);
  const hal::Pose2 round = written.transforms[0].from_to * back->from_to;
  CHECK(round.x == Approx(0.0).margin(1e-12));
  CHECK(round.y == Approx(0.0).margin(1e-12));
  CHECK(round.theta == Approx(0.0).margin(1e-12));

  SQLite::Statement view(db.sql(), "SELECT room, place, theta_deg FROM places_by_room");
  std::vector<std::string> rows;
  while (view.executeStep())
    rows.push_back(view.getColumn(0).getString() + "/" + view.getColumn(1).getString() + " " +
                   view.getColumn(2).getString());
  CHECK(rows == std::vector<std::string>{"hall/door -171.89", "lab/desk 57.3", "lab/sink 0.0"});
}

TEST_CASE("rewriting a room or place replaces its grid and leaves no orphan", "[unit]") {
  test::TempDir dir;
  Database db(dir.file("rw.db"), OpenMode::kReadWrite);
  MapStore maps(db);
  maps.write_room({"lab", "", test::sample_grid("room", 32, 32, 1)});
  maps.write_place({"desk", "lab", {1, 1, 0}, test::sample_grid("place", 32, 32, 2)});
  const GridRecord new_room = test::sample_grid("room", 40, 20, 3);
  const PlaceRecord moved{"desk", "lab", {2, -1, 0.5}, test::sample_grid("place", 16, 16, 4)};
  maps.write_room({"lab", "", new_room});
  maps.write_place(moved);
  CHECK(maps.read_room("lab")->grid == new_room);
  CHECK(*maps.read_place("desk") == moved);
  CHECK(count(db, "SELECT count(*) FROM grids") == 2);
  CHECK(count(db, "SELECT count(*) FROM grid_owners WHERE owner = 'no owner'") == 0);
}

TEST_CASE("map writes refuse bad records, naming what is wrong", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("bad.db");
  Database db(path, OpenMode::kReadWrite);
  MapStore maps(db);
  GridRecord g = test::sample_grid("room", 8, 8, 1);
  g.cells.pop_back();
  CHECK_THROWS_WITH(maps.write_room({"lab", "", g}),
                    Catch::Contains(path) && Catch::Contains("room 'lab'") &&
                        Catch::Contains("63 cells, expected 8 x 8"));
  CHECK_THROWS_WITH(maps.write_room({"lab", "", test::sample_grid("place", 8, 8, 1)}),
                    Catch::Contains("grid kind 'place', expected 'room'"));
  CHECK_THROWS_WITH(maps.write_room({std::string(40, 'x'), "", test::sample_grid("room", 8, 8, 1)}),
                    Catch::Contains("1 to 39 characters"));
  g = test::sample_grid("room", 8, 8, 1);
  g.prior = 1.0;
  CHECK_THROWS_WITH(maps.write_room({"lab", "", g}), Catch::Contains("prior"));
  maps.write_room({"lab", "", test::sample_grid("room", 8, 8, 1)});
  CHECK_THROWS_WITH(maps.write_transform({"lab", "hall", {}}), Catch::Contains("no room named 'hall'"));
  CHECK_THROWS_WITH(maps.write_place({"p", "lab", {0, 0, 4.0}, test::sample_grid("place", 8, 8, 1)}),
                    Catch::Contains("theta in [-pi, pi]"));
  CHECK(count(db, "SELECT count(*) FROM grids") == 1);
}

TEST_CASE("replace_all swaps the whole map and drops the old network with it", "[unit]") {
  test::TempDir dir;
  Database db(dir.file("replace.db"), OpenMode::kReadWrite);
  MapStore maps(db);
  NetworkStore net(db);
  maps.replace_all(sample_map());
  net.upsert_link({"desk", "door", 0.8, 1, 0});
  net.apply_outcome(0, 10, "desk", "door", LinkOutcome::kSuccess, 0.9);

  MapRecord next;
  next.rooms.push_back({"annex", "room/annex", test::sample_grid("room", 16, 16, 9)});
  next.places.push_back({"desk", "annex", {0.5, 0.5, 0}, test::sample_grid("place", 16, 16, 10)});
  maps.replace_all(next);
  CHECK(maps.read_all() == next);
  CHECK(net.read_links().empty());
  CHECK(count(db, "SELECT count(*) FROM link_events") == 0);
  CHECK(count(db, "SELECT count(*) FROM grids") == 2);

  // A map that fails half-way (a place in a room it does not have) leaves the old one.
  MapRecord broken = sample_map();
  broken.places.push_back({"attic", "roof", {}, test::sample_grid("place", 8, 8, 11)});
  CHECK_THROWS_WITH(maps.replace_all(broken), Catch::Contains("no room named 'roof'"));
  CHECK(maps.read_all() == next);
}

TEST_CASE("removing a place takes its grid, its links and their history with it", "[unit]") {
  test::TempDir dir;
  Database db(dir.file("remove.db"), OpenMode::kReadWrite);
  MapStore maps(db);
  NetworkStore net(db);
  maps.replace_all(sample_map());
  net.upsert_link({"desk", "door", 0.8, 1, 0});
  net.upsert_link({"door", "desk", 0.7, 0, 0});
  net.upsert_link({"door", "sink", 0.6, 0, 0});
  net.apply_outcome(0, 10, "desk", "door", LinkOutcome::kSuccess, 0.9);
  net.apply_outcome(0, 20, "door", "sink", LinkOutcome::kFailure, 0.4);

  CHECK(maps.remove_place("desk"));
  CHECK_FALSE(maps.read_place("desk"));
  CHECK(maps.place_names() == std::vector<std::string>{"door", "sink"});
  const std::vector<LinkRecord> left = net.read_links();
  REQUIRE(left.size() == 1);
  CHECK(left[0].from == "door");
  CHECK(left[0].to == "sink");
  CHECK(count(db, "SELECT count(*) FROM link_events") == 1);
  CHECK(count(db, "SELECT count(*) FROM grids") == 4);  // two rooms, two places
  CHECK(count(db, "SELECT count(*) FROM grid_owners WHERE owner = 'no owner'") == 0);
  CHECK_FALSE(maps.remove_place("desk"));
  CHECK(maps.read_room("lab"));  // the room stays
}

}  // namespace
}  // namespace magellan::storage

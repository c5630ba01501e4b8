#include <catch2/catch.hpp>

#include <SQLiteCpp/Statement.h>

#include "storage/checker.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

// A small taught map with a network: rooms lab and hall, places desk, door, sink.
void make_map(const std::string& path) {
  Database db(path, OpenMode::kReadWrite);
  MapStore maps(db);
  NetworkStore net(db);
  Batch batch(db);
  maps.write_room({"lab", "", test::sample_grid("room", 128, 128, 1)});
  maps.write_room({"hall", "", test::sample_grid("room", 64, 64, 2)});
  maps.write_place({"desk", "lab", {1, 2, 0}, test::sample_grid("place", 128, 128, 3)});
  maps.write_place({"door", "hall", {0, 1, 0}, test::sample_grid("place", 128, 128, 4)});
  maps.write_place({"sink", "lab", {2, 2, 0}, test::sample_grid("place", 32, 32, 5)});
  net.upsert_link({"desk", "door", 0.9, 0, 0});
  net.upsert_link({"door", "sink", 0.5, 0, 0});
  net.apply_outcome(0, 3, "desk", "door", LinkOutcome::kFailure, 0.6);
  batch.commit();
}

std::int64_t grid_of_place(const std::string& path, const std::string& place) {
  SQLite::Database raw(path, SQLite::OPEN_READONLY);
  SQLite::Statement q(raw, "SELECT grid_id FROM places WHERE name = ?");
  q.bind(1, place);
  REQUIRE(q.executeStep());
  return q.getColumn(0).getInt64();
}

const CheckItem* item(const CheckReport& r, const std::string& name) {
  for (const auto& i : r.items)
    if (i.check == name) return &i;
  return nullptr;
}

TEST_CASE("db check passes a sound database and lists what it checked", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("ok.db");
  make_map(path);
  const CheckReport r = check_database(path);
  CHECK(r.ok());
  CHECK(r.faults.empty());
  for (const char* name : {"file", "schema", "integrity_check", "foreign_key_check",
                           "rooms and places", "links", "grid checksums", "contents"}) {
    const CheckItem* i = item(r, name);
    REQUIRE(i);
    CHECK(i->ok);
  }
  CHECK(item(r, "grid checksums")->detail == "5 ok");
  CHECK(item(r, "contents")->detail == "2 rooms, 3 places, 2 links, 1 link events, 0 runs, 0 place comparisons");
}

// SQLite keeps a whole-number REAL as an integer on disk, so -0.0 reads back as 0.0: a pose
// or transform with a negative zero (a transform composed from rotations, say) still passes.
TEST_CASE("poses and transforms with a negative zero pass the row checksums", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("zero.db");
  {
    Database db(path, OpenMode::kReadWrite);
    MapStore maps(db);
    Batch batch(db);
    maps.write_room({"lab", "", test::sample_grid("room", 64, 64, 1)});
    maps.write_room({"hall", "", test::sample_grid("room", 64, 64, 2)});
    maps.write_place({"desk", "lab", {-0.0, 2.0, -0.0}, test::sample_grid("place", 32, 32, 3)});
    maps.write_transform({"lab", "hall", {-0.0, -3.6, -0.0}});
    batch.commit();
  }
  const CheckReport r = check_database(path);
  CHECK(r.faults.empty());
  CHECK(r.ok());
}

TEST_CASE("a grid whose checksum fails is reported by grid id and owner", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("sum.db");
  make_map(path);
  const std::int64_t door = grid_of_place(path, "door");
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("UPDATE grids SET checksum = (checksum | 1) - (checksum & 1) WHERE id = " + std::to_string(door));
  }
  const CheckReport r = check_database(path);
  CHECK_FALSE(r.ok());
  REQUIRE(r.faults.size() == 1);
  CHECK_THAT(r.faults[0], Catch::StartsWith(path + ": grid " + std::to_string(door) +
                                            " (place 'door'): checksum mismatch"));
  CHECK(item(r, "grid checksums")->detail == "1 of 5 bad");
  CHECK(item(r, "integrity_check")->ok);  // SQLite itself sees nothing wrong

  // Reading the place refuses the damaged grid with the same words.
  Database db(path, OpenMode::kReadOnly);
  MapStore maps(db);
  CHECK_THROWS_WITH(maps.read_place("door"),
                    Catch::Contains(path) && Catch::Contains("(place 'door'): checksum mismatch"));
  CHECK(maps.read_place("desk"));
}

TEST_CASE("damaged grid bytes and disagreeing headers are reported by owner", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("blob.db");
  make_map(path);
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    // One changed byte (the 100th) in the lab's room grid.
    SQLite::Statement get(raw, "SELECT g.id, g.data FROM grids g JOIN rooms r ON r.grid_id = g.id "
                               "WHERE r.name = 'lab'");
    REQUIRE(get.executeStep());
    const std::int64_t id = get.getColumn(0).getInt64();
    std::string bytes = get.getColumn(1).getString();
    get.reset();
    bytes[99] = static_cast<char>(bytes[99] ^ 0x10);
    SQLite::Statement put(raw, "UPDATE grids SET data = ? WHERE id = ?");
    put.bind(1, bytes.data(), static_cast<int>(bytes.size()));
    put.bind(2, id);
    REQUIRE(put.exec() == 1);
    // The sink's grid row claims another size than its blob holds.
    raw.exec("UPDATE grids SET width = 16 WHERE id = (SELECT grid_id FROM places WHERE name = 'sink')");
  }
  const CheckReport r = check_database(path);
  REQUIRE(r.faults.size() == 2);
  CHECK_THAT(r.faults[0], Catch::Contains("(room 'lab'): checksum mismatch"));
  CHECK_THAT(r.faults[1], Catch::Contains("(place 'sink'): grid blob holds 32 x 32 cells, the grid "
                                          "row says 16 x 32"));
}

TEST_CASE("dangling references written with foreign keys off are found", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("refs.db");
  make_map(path);
  const std::int64_t sink = grid_of_place(path, "sink");
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA foreign_keys = OFF");
    raw.exec("DELETE FROM grids WHERE id = " + std::to_string(sink));
    raw.exec("DELETE FROM places WHERE name = 'door'");  // links desk->door, door->sink dangle
  }
  const CheckReport r = check_database(path);
  CHECK_FALSE(r.ok());
  CHECK_FALSE(item(r, "foreign_key_check")->ok);
  CHECK_FALSE(item(r, "rooms and places")->ok);
  CHECK_FALSE(item(r, "links")->ok);
  CHECK(item(r, "grid checksums")->ok);
  bool named_sink = false, named_link = false;
  for (const auto& f : r.faults) {
    CHECK_THAT(f, Catch::StartsWith(path + ": "));
    named_sink |= f.find("place 'sink' refers to grid " + std::to_string(sink) +
                         ", which does not exist") != std::string::npos;
    named_link |= f.find("refers to place") != std::string::npos;
  }
  CHECK(named_sink);
  CHECK(named_link);
}

TEST_CASE("db check refuses files without a magellan schema", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("bare.db");
  {
    SQLite::Database raw(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    raw.exec("CREATE TABLE t (x); DROP TABLE t;");  // a valid SQLite file with no tables
  }
  CheckReport r = check_database(path);
  REQUIRE(r.faults.size() == 1);
  CHECK_THAT(r.faults[0], Catch::Contains(path) &&
                              Catch::Contains("no magellan schema (user_version 0, no tables)"));
  test::write_bytes(path, "");
  r = check_database(path);
  REQUIRE(r.faults.size() == 1);
  CHECK_THAT(r.faults[0], Catch::Contains(path) && Catch::Contains("empty file"));
}

}  // namespace
}  // namespace magellan::storage

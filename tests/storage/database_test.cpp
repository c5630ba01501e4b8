#include <catch2/catch.hpp>

#include <SQLiteCpp/Statement.h>
#include <filesystem>

#include "storage/checker.hpp"
#include "storage/database.hpp"
#include "storage/database_file.hpp"
#include "storage/grid_codec.hpp"
#include "storage/map_store.hpp"
#include "storage/migrations.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

std::int64_t pragma(Database& db, const std::string& name) {
  SQLite::Statement q(db.sql(), "PRAGMA " + name);
  REQUIRE(q.executeStep());
  return q.getColumn(0).getInt64();
}

std::string text_pragma(Database& db, const std::string& name) {
  SQLite::Statement q(db.sql(), "PRAGMA " + name);
  REQUIRE(q.executeStep());
  return q.getColumn(0).getString();
}

RoomRecord room(const std::string& name, std::uint64_t seed) {
  return {name, "", test::sample_grid("room", 32, 32, seed)};
}

TEST_CASE("a new database gets the schema, WAL, foreign keys and full sync", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("new.db");
  Database db(path, OpenMode::kReadWrite);
  CHECK(db.opened_version() == 0);
  CHECK(pragma(db, "user_version") == latest_schema_version());
  CHECK(latest_schema_version() == 4);
  CHECK(static_cast<std::uint32_t>(pragma(db, "application_id")) == kApplicationId);
  CHECK(text_pragma(db, "journal_mode") == "wal");
  CHECK(pragma(db, "foreign_keys") == 1);
  CHECK(pragma(db, "synchronous") == 2);  // FULL

  // Every table is STRICT; the views for people exist.
  SQLite::Statement tables(db.sql(),
                           "SELECT name, strict FROM pragma_table_list WHERE schema = 'main' AND "
                           "type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name");
  std::vector<std::string> names;
  while (tables.executeStep()) {
    names.push_back(tables.getColumn(0).getString());
    CHECK(tables.getColumn(1).getInt() == 1);
  }
  CHECK(names == std::vector<std::string>{"grids", "link_events", "links", "map_state",
                                          "place_similarity", "place_similarity_complete", "places",
                                          "recognition_results", "room_transforms", "rooms",
                                          "runs"});
  for (const char* view : {"link_confidence", "places_by_room", "grid_owners", "place_similarity_by_name"}) {
    SQLite::Statement q(db.sql(), "SELECT count(*) FROM sqlite_schema WHERE type = 'view' AND name = ?");
    q.bind(1, view);
    q.executeStep();
    CHECK(q.getColumn(0).getInt() == 1);
  }
}

TEST_CASE("reopening a current database migrates nothing and keeps its contents", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("m.db");
  {
    Database db(path, OpenMode::kReadWrite);
    MapStore(db).write_room(room("lab", 1));
  }
  Database again(path, OpenMode::kReadWrite);
  CHECK(again.opened_version() == latest_schema_version());
  CHECK(MapStore(again).room_names() == std::vector<std::string>{"lab"});
  Database ro(path, OpenMode::kReadOnly);
  CHECK(MapStore(ro).read_room("lab")->grid == room("lab", 1).grid);
}

// A version 1 database as the first release wrote it: its schema alone, and rows written by
// SQL (version 1 had no row checksums), for the upgrade test.
void write_version_1(const std::string& path) {
  SQLite::Database raw(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  SQLite::Transaction tx(raw);
  raw.exec(migrations()[0].sql);
  raw.exec("PRAGMA user_version = 1");
  raw.exec("PRAGMA application_id = " + std::to_string(static_cast<std::int32_t>(kApplicationId)));
  for (int id = 1; id <= 3; ++id) {
    const GridRecord g = test::sample_grid(id < 3 ? "room" : "place", 32, 32, static_cast<std::uint64_t>(id));
    const EncodedGrid e = encode_grid_cells(g.width, g.height, g.cells);
    SQLite::Statement q(raw, "INSERT INTO grids VALUES (?, ?, 32, 32, ?, ?, ?, ?, ?, ?, 1, ?, ?)");
    q.bind(1, id);
    q.bind(2, g.kind);
    q.bind(3, g.resolution_m);
    q.bind(4, g.origin.x);
    q.bind(5, g.origin.y);
    q.bind(6, g.origin.theta);
    q.bind(7, g.prior);
    q.bind(8, to_string(e.encoding));
    q.bind(9, e.blob.data(), static_cast<int>(e.blob.size()));
    q.bind(10, static_cast<std::int64_t>(e.checksum));
    q.exec();
  }
  raw.exec("INSERT INTO rooms VALUES (1, 'lab', 1, 'room/lab'), (2, 'hall', 2, 'room/hall');");
  raw.exec("INSERT INTO places VALUES (1, 'desk', 1, 1.5, -2.0, 0.5, 3);");
  raw.exec("INSERT INTO room_transforms VALUES (1, 2, 3.0, 0.5, 0.25);");
  tx.commit();
}

TEST_CASE("a reader of an older file upgrades it where it can be written, then reads it", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("v1.db");
  write_version_1(path);
  {
    Database db(path, OpenMode::kReadOnly);
    CHECK(db.opened_version() == 1);
    CHECK(pragma(db, "user_version") == latest_schema_version());
    const auto desk = MapStore(db).read_place("desk");
    REQUIRE(desk);
    CHECK(desk->pose_in_room == hal::Pose2{1.5, -2.0, 0.5});
  }
  CHECK(check_database(path).ok());
}

TEST_CASE("a version 1 database with a map is upgraded to version 4 with its rows checksummed",
          "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("v1.db");
  write_version_1(path);
  {
    Database db(path, OpenMode::kReadWrite);
    CHECK(db.opened_version() == 1);
    CHECK(pragma(db, "user_version") == 4);
    SQLite::Statement similarity(db.sql(), "SELECT count(*) FROM place_similarity");
    REQUIRE(similarity.executeStep());
    CHECK(similarity.getColumn(0).getInt() == 0);
    MapStore maps(db);
    CHECK_FALSE(maps.teaching_unfinished());
    const auto desk = maps.read_place("desk");
    REQUIRE(desk);
    CHECK(desk->pose_in_room == hal::Pose2{1.5, -2.0, 0.5});
    CHECK(desk->grid.cells == test::sample_grid("place", 32, 32, 3).cells);
    CHECK(maps.read_transform("lab", "hall")->from_to == hal::Pose2{3.0, 0.5, 0.25});
  }
  const CheckReport r = check_database(path);
  for (const std::string& f : r.faults) UNSCOPED_INFO(f);
  CHECK(r.ok());
  // From now on every change of the map advances its generation.
  Database db(path, OpenMode::kReadWrite);
  MapStore maps(db);
  const std::int64_t before = maps.generation();
  maps.write_room(room("lab", 9));
  CHECK(maps.generation() > before);
}

TEST_CASE("migrations run inside the caller's transaction and vanish with its rollback", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("raw.db");
  SQLite::Database raw(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  {
    SQLite::Transaction tx(raw);
    apply_migrations(raw, 0);
    SQLite::Statement v(raw, "PRAGMA user_version");
    v.executeStep();
    CHECK(v.getColumn(0).getInt() == latest_schema_version());
  }  // rolled back
  SQLite::Statement v(raw, "PRAGMA user_version");
  v.executeStep();
  CHECK(v.getColumn(0).getInt() == 0);
  SQLite::Statement t(raw, "SELECT count(*) FROM sqlite_schema");
  t.executeStep();
  CHECK(t.getColumn(0).getInt() == 0);
}

TEST_CASE("an empty file opened for writing becomes a magellan database", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("empty.db");
  test::write_bytes(path, "");
  CHECK_THROWS_WITH(Database(path, OpenMode::kReadOnly),
                    Catch::Contains(path) && Catch::Contains("no magellan schema"));
  {
    Database db(path, OpenMode::kReadWrite);
    CHECK(db.opened_version() == 0);
  }
  Database ro(path, OpenMode::kReadOnly);
  CHECK(ro.opened_version() == latest_schema_version());
}

TEST_CASE("a missing file is created for writing and refused for reading", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("missing.db");
  CHECK_THROWS_WITH(Database(path, OpenMode::kReadOnly),
                    Catch::Contains(path) && Catch::Contains("no such file"));
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK_THROWS_WITH(Database(dir.file("no/such/folder.db"), OpenMode::kReadWrite),
                    Catch::Contains("no/such/folder.db") && Catch::Contains("cannot open"));
}

TEST_CASE("a database of a newer schema is refused and left untouched", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("newer.db");
  {
    Database db(path, OpenMode::kReadWrite);
    MapStore(db).write_room(room("lab", 2));
    db.sql().exec("PRAGMA user_version = " + std::to_string(latest_schema_version() + 1));
  }
  REQUIRE_FALSE(std::filesystem::exists(path + "-wal"));  // checkpointed on close
  const std::string before = test::read_bytes(path);
  for (const OpenMode mode : {OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    try {
      Database db(path, mode);
      FAIL("a newer database was opened");
    } catch (const StorageError& e) {
      CHECK(e.file() == path);
      CHECK_THAT(e.what(), Catch::Contains("newer magellan") &&
                               Catch::Contains("schema version " + std::to_string(latest_schema_version() + 1)) &&
                               Catch::Contains("untouched"));
    }
  }
  const CheckReport report = check_database(path);
  CHECK_FALSE(report.ok());
  REQUIRE(report.faults.size() == 1);
  CHECK_THAT(report.faults[0], Catch::Contains(path) && Catch::Contains("newer"));
  CHECK(test::read_bytes(path) == before);
  CHECK_FALSE(std::filesystem::exists(path + "-wal"));
  CHECK_FALSE(std::filesystem::exists(path + "-shm"));
}

TEST_CASE("another program's SQLite database is refused and left untouched", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("other.db");
  {
    SQLite::Database other(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    other.exec("CREATE TABLE accounts (id INTEGER PRIMARY KEY, owner TEXT)");
  }
  const std::string before = test::read_bytes(path);
  CHECK_THROWS_WITH(Database(path, OpenMode::kReadWrite),
                    Catch::Contains(path) && Catch::Contains("no magellan schema") &&
                        Catch::Contains("refusing"));
  CHECK_THROWS_WITH(Database(path, OpenMode::kReadOnly),
                    Catch::Contains("no magellan schema (user_version 0, 1 tables"));
  {
    SQLite::Database other(path, SQLite::OPEN_READWRITE);
    other.exec("PRAGMA application_id = 1234");
  }
  const std::string marked = test::read_bytes(path);
  CHECK_THROWS_WITH(Database(path, OpenMode::kReadWrite), Catch::Contains("another program"));
  CHECK(test::read_bytes(path) == marked);
  CHECK(before != marked);
}

TEST_CASE("the schema's CHECK constraints and STRICT types refuse bad rows", "[unit]") {
  test::TempDir dir;
  Database db(dir.file("c.db"), OpenMode::kReadWrite);
  MapStore maps(db);
  maps.write_room(room("lab", 3));
  PlaceRecord a{"a", "lab", {1, 2, 0.5}, test::sample_grid("place", 8, 8, 4)};
  PlaceRecord b{"b", "lab", {3, 2, 0.5}, test::sample_grid("place", 8, 8, 5)};
  maps.write_place(a);
  maps.write_place(b);
  auto& sql = db.sql();
  const char* insert_link =
      "INSERT INTO links (from_place, to_place, confidence) SELECT x.id, y.id, %s FROM places x, "
      "places y WHERE x.name = 'a' AND y.name = 'b'";
  char buf[256];
  for (const char* bad : {"0.0", "1.5", "-0.1"}) {
    std::snprintf(buf, sizeof buf, insert_link, bad);
    CHECK_THROWS_WITH(sql.exec(buf), Catch::Contains("CHECK constraint failed"));
  }
  std::snprintf(buf, sizeof buf, insert_link, "1.0");
  sql.exec(buf);
  CHECK_THROWS_WITH(sql.exec(buf), Catch::Contains("UNIQUE constraint failed"));  // one row per pair
  CHECK_THROWS_WITH(sql.exec("UPDATE grids SET width = 'wide'"),
                    Catch::Contains("cannot store TEXT value in INTEGER column"));
  CHECK_THROWS_WITH(sql.exec("UPDATE grids SET kind = 'sketch'"), Catch::Contains("CHECK constraint"));
  CHECK_THROWS_WITH(sql.exec("DELETE FROM grids"), Catch::Contains("FOREIGN KEY constraint failed"));
  CHECK_THROWS_WITH(sql.exec("UPDATE places SET name = ''"), Catch::Contains("CHECK constraint"));
}

TEST_CASE("a batch is all or nothing, and a failed operation inside it undoes only itself", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("b.db");
  Database db(path, OpenMode::kReadWrite);
  MapStore maps(db);
  {
    Batch batch(db);
    maps.write_room(room("lab", 6));
    maps.write_room(room("hall", 7));
  }  // not committed
  CHECK_FALSE(maps.has_map());
  {
    Batch batch(db);
    maps.write_room(room("lab", 6));
    // The room does not exist: this write fails and leaves no grid behind.
    CHECK_THROWS_WITH(maps.write_place({"door", "kitchen", {}, test::sample_grid("place", 8, 8, 1)}),
                      Catch::Contains(path) && Catch::Contains("no room named 'kitchen'"));
    maps.write_room(room("hall", 7));
    batch.commit();
  }
  CHECK(maps.room_names() == std::vector<std::string>{"hall", "lab"});
  SQLite::Statement grids(db.sql(), "SELECT count(*) FROM grids");
  grids.executeStep();
  CHECK(grids.getColumn(0).getInt() == 2);
}

}  // namespace
}  // namespace magellan::storage

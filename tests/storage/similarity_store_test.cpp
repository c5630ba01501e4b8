#include <catch2/catch.hpp>

#include <SQLiteCpp/Statement.h>

#include "storage/checker.hpp"
#include "storage/map_store.hpp"
#include "storage/similarity_store.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

void three_places(Database& db) {
  MapStore maps(db);
  maps.write_room({"lab", "", test::sample_grid("room", 16, 16, 1)});
  for (const char* name : {"a", "b", "c"})
    maps.write_place({name, "lab", {}, test::sample_grid("place", 8, 8, name[0])});
}

const CheckItem* item(const CheckReport& r, const std::string& name) {
  for (const auto& i : r.items)
    if (i.check == name) return &i;
  return nullptr;
}

}  // namespace

TEST_CASE("a place's comparisons are stored, replaced and read back in rank order", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("sim.db");
  Database db(path, OpenMode::kReadWrite);
  three_places(db);
  SimilarityStore store(db);
  const PlaceSimilarity a{"a", true, {{"a", "c", 60, 64, 40, {0.1, 0.0, 0.2}}, {"a", "b", 20, 64, 40, {}}}};
  store.write(a);
  store.write({"b", false, {{"b", "a", 10, 64, 30, {}}}});
  CHECK(store.read_all() == std::vector<PlaceSimilarity>{a, {"b", false, {{"b", "a", 10, 64, 30, {}}}}});
  store.write({"a", true, {{"a", "b", 50, 64, 40, {}}}});  // replaces a's rows
  CHECK(store.read_all().front() == PlaceSimilarity{"a", true, {{"a", "b", 50, 64, 40, {}}}});
  CHECK_THROWS_WITH(store.write({"a", true, {{"a", "zz", 1, 64, 40, {}}}}), Catch::Contains("no place named 'zz'"));
  CHECK_THROWS_WITH(store.write({"a", true, {{"a", "a", 1, 64, 40, {}}}}), Catch::Contains("not compared with itself"));
  CHECK_THROWS_WITH(store.write({"a", true, {{"a", "b", 70, 64, 40, {}}}}), Catch::Contains("out of range"));
  // Removing a place removes every comparison with it.
  db.sql().exec("DELETE FROM places WHERE name = 'b'");
  CHECK(store.read_all() == std::vector<PlaceSimilarity>{{"a", true, {}}});
}

TEST_CASE("db check finds similarity rows the constraints cannot", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("sim.db");
  {
    Database db(path, OpenMode::kReadWrite);
    three_places(db);
    SimilarityStore(db).write({"a", true, {{"a", "c", 60, 64, 40, {}}, {"a", "b", 20, 64, 40, {}}}});
  }
  CheckReport ok = check_database(path);
  REQUIRE(item(ok, "place similarity"));
  CHECK(item(ok, "place similarity")->ok);
  CHECK_THAT(item(ok, "contents")->detail, Catch::Contains("2 place comparisons"));
  {
    Database db(path, OpenMode::kReadWrite);
    // Out of score order, and a rank gap.
    db.sql().exec("UPDATE place_similarity SET rank = 5 WHERE other_id = (SELECT id FROM places WHERE name = 'b')");
    db.sql().exec("UPDATE place_similarity SET score = 10 WHERE other_id = (SELECT id FROM places WHERE name = 'c')");
  }
  const CheckReport bad = check_database(path);
  CHECK_FALSE(bad.ok());
  CHECK_FALSE(item(bad, "place similarity")->ok);
  bool gap = false, order = false;
  for (const auto& f : bad.faults) {
    gap = gap || f.find("ranks are not 0 to 1") != std::string::npos;
    order = order || f.find("ranked above a more alike place") != std::string::npos;
  }
  CHECK(gap);
  CHECK(order);
}

}  // namespace magellan::storage

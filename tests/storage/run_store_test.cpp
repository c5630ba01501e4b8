#include <catch2/catch.hpp>

#include "storage/map_store.hpp"
#include "storage/run_store.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

TEST_CASE("runs and recognition results read back as written", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  RunRecord first{0, "2024-05-01T10:00:00Z", "ncarai", 0xFFFFFFFFFFFFFFF1ull, "0.1.0",
                  "--seconds 60"};
  RunRecord second{0, "2024-05-02T11:30:00+02:00", "stanford", 1, "0.1.0", ""};
  {
    Database db(path, OpenMode::kReadWrite);
    MapStore maps(db);
    maps.write_room({"lab", "", test::sample_grid("room", 16, 16, 1)});
    maps.write_place({"desk", "lab", {}, test::sample_grid("place", 16, 16, 2)});
    RunStore runs(db);
    first.id = runs.start_run(first);
    second.id = runs.start_run(second);
    CHECK(first.id != second.id);
    runs.add_recognition({second.id, 40, "desk", {1.0, 2.0, 0.5}, 812, 640, 172, "recognized"});
    runs.add_recognition({second.id, 12, "", {0, 0, 0}, 300, 298, 2, "not_recognized"});
    CHECK_THROWS_WITH(runs.add_recognition({second.id, 50, "desk", {}, 1, 1, 0, "maybe"}),
                      Catch::Contains(path) && Catch::Contains("outcome 'maybe'"));
    CHECK_THROWS_WITH(runs.add_recognition({second.id, 50, "attic", {}, 1, 1, 0, "ambiguous"}),
                      Catch::Contains("no place named 'attic'"));
    CHECK_THROWS_WITH(runs.start_run({0, "", "w", 0, "v", ""}), Catch::Contains("start time"));
  }
  Database db(path, OpenMode::kReadOnly);
  RunStore runs(db);
  CHECK(runs.read_runs() == std::vector<RunRecord>{first, second});
  CHECK(*runs.read_run(first.id) == first);  // the full 64-bit seed survives
  CHECK_FALSE(runs.read_run(12345));
  const auto results = runs.read_recognitions(second.id);
  CHECK(results == std::vector<RecognitionRecord>{
                       {second.id, 12, "", {0, 0, 0}, 300, 298, 2, "not_recognized"},
                       {second.id, 40, "desk", {1.0, 2.0, 0.5}, 812, 640, 172, "recognized"}});
  CHECK(runs.read_recognitions(first.id).empty());
}

}  // namespace
}  // namespace magellan::storage

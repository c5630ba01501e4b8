#include <catch2/catch.hpp>

#include <SQLiteCpp/Statement.h>

#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "storage/run_store.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

void three_places(Database& db) {
  MapStore maps(db);
  maps.write_room({"lab", "", test::sample_grid("room", 16, 16, 1)});
  for (const char* name : {"a", "b", "c"})
    maps.write_place({name, "lab", {}, test::sample_grid("place", 8, 8, name[0])});
}

TEST_CASE("upserting a link keeps one row per directed pair", "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("net.db");
  Database db(path, OpenMode::kReadWrite);
  three_places(db);
  NetworkStore net(db);
  net.upsert_link({"a", "b", 0.5, 0, 0});
  net.upsert_link({"b", "a", 0.25, 2, 3});
  net.upsert_link({"a", "b", 0.75, 4, 1});  // overwrites a -> b
  CHECK(net.read_links() == std::vector<LinkRecord>{{"a", "b", 0.75, 4, 1}, {"b", "a", 0.25, 2, 3}});
  CHECK(*net.read_link("b", "a") == LinkRecord{"b", "a", 0.25, 2, 3});
  CHECK_FALSE(net.read_link("a", "c"));

  CHECK_THROWS_WITH(net.upsert_link({"a", "c", 0.0, 0, 0}),
                    Catch::Contains(path) && Catch::Contains("outside (0, 1]"));
  CHECK_THROWS_WITH(net.upsert_link({"a", "c", 1.01, 0, 0}), Catch::Contains("outside (0, 1]"));
  CHECK_THROWS_WITH(net.upsert_link({"a", "zz", 0.5, 0, 0}), Catch::Contains("no place named 'zz'"));
  CHECK_THROWS_WITH(net.upsert_link({"a", "a", 0.5, 0, 0}), Catch::Contains("two different places"));
  CHECK(net.read_links().size() == 2);

  CHECK(net.remove_link("b", "a"));
  CHECK_FALSE(net.remove_link("b", "a"));
  CHECK(net.read_links().size() == 1);
}

TEST_CASE("link outcomes update the link and append a history that chains", "[unit]") {
  test::TempDir dir;
  Database db(dir.file("hist.db"), OpenMode::kReadWrite);
  three_places(db);
  NetworkStore net(db);
  RunStore runs(db);
  const std::int64_t run = runs.start_run({0, "2024-05-01T10:00:00Z", "ncarai", 7, "0.1.0", ""});
  net.upsert_link({"a", "b", 0.5, 0, 0});
  net.upsert_link({"b", "c", 1.0, 0, 0});

  const LinkOutcome S = LinkOutcome::kSuccess, F = LinkOutcome::kFailure;
  const std::vector<std::pair<LinkOutcome, double>> steps = {{S, 0.6}, {S, 0.7}, {F, 0.35}, {S, 0.45}};
  std::int64_t tick = 100;
  for (const auto& [outcome, after] : steps) {
    const LinkEvent e = net.apply_outcome(run, tick, "a", "b", outcome, after);
    CHECK(e.after == after);
    tick += 50;
  }
  net.apply_outcome(0, 5, "b", "c", F, 0.5);  // outside a recorded run

  CHECK(*net.read_link("a", "b") == LinkRecord{"a", "b", 0.45, 3, 1});
  const std::vector<LinkEvent> h = net.history("a", "b");
  REQUIRE(h.size() == 4);
  double before = 0.5;
  for (std::size_t i = 0; i < h.size(); ++i) {
    CHECK(h[i].run_id == run);
    CHECK(h[i].tick == 100 + 50 * static_cast<std::int64_t>(i));
    CHECK(h[i].outcome == steps[i].first);
    CHECK(h[i].before == before);
    CHECK(h[i].after == steps[i].second);
    before = h[i].after;
  }
  CHECK(net.run_history(run) == h);
  REQUIRE(net.run_history(0).size() == 1);
  CHECK(net.run_history(0)[0] == LinkEvent{0, 5, "b", "c", F, 1.0, 0.5});

  // The view people read: names, counts, the last outcome and when.
  SQLite::Statement v(db.sql(),
                      "SELECT from_place, to_place, confidence, successes, failures, last_outcome, "
                      "last_run_started_at, last_tick FROM link_confidence");
  REQUIRE(v.executeStep());
  CHECK(v.getColumn(0).getString() == "a");
  CHECK(v.getColumn(1).getString() == "b");
  CHECK(v.getColumn(2).getDouble() == 0.45);
  CHECK(v.getColumn(3).getInt() == 3);
  CHECK(v.getColumn(4).getInt() == 1);
  CHECK(v.getColumn(5).getString() == "success");
  CHECK(v.getColumn(6).getString() == "2024-05-01T10:00:00Z");
  CHECK(v.getColumn(7).getInt() == 250);
  REQUIRE(v.executeStep());
  CHECK(v.getColumn(5).getString() == "failure");
  CHECK(v.getColumn(6).isNull());
}

TEST_CASE("an outcome for a missing link, or a bad confidence, writes nothing", "[unit]") {
  test::TempDir dir;
  Database db(dir.file("miss.db"), OpenMode::kReadWrite);
  three_places(db);
  NetworkStore net(db);
  net.upsert_link({"a", "b", 0.5, 0, 0});
  CHECK_THROWS_WITH(net.apply_outcome(0, 1, "a", "c", LinkOutcome::kSuccess, 0.6),
                    Catch::Contains("no link 'a' -> 'c'"));
  CHECK_THROWS_WITH(net.apply_outcome(0, 1, "a", "b", LinkOutcome::kSuccess, 0.0),
                    Catch::Contains("outside (0, 1]"));
  // A run id that does not exist breaks a foreign key: the link update is undone too.
  CHECK_THROWS_WITH(net.apply_outcome(99, 1, "a", "b", LinkOutcome::kFailure, 0.25),
                    Catch::Contains("FOREIGN KEY"));
  CHECK(*net.read_link("a", "b") == LinkRecord{"a", "b", 0.5, 0, 0});
  CHECK(net.history("a", "b").empty());
}

}  // namespace
}  // namespace magellan::storage

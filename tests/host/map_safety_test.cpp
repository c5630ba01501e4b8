// A stored map is used only when `db check` would pass it, and written back only over the map
// it came from: damage is refused at load with the words db check uses, and an adapted map
// never overwrites one that was taught again, imported or adapted by someone else meanwhile.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <catch2/catch.hpp>

#include <cstring>
#include <string>

#include "host/map_database.hpp"
#include "storage/checker.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "tests/support/map_fixtures.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::test {
namespace {

using controller::core::Controller;

const host::RunInfo kRun{"synthetic", 1, "test"};

std::string saved_map(const TempDir& dir, const std::string& name, int version = 0) {
  const std::string db = dir.file(name);
  host::save_taught_map(db, false, kRun, *controller_with(synthetic_map(version), synthetic_links(version)));
  return db;
}

// The damaged file must fail db check, and loading it must fail with db check's first fault.
void expect_refused_as_db_check_says(const std::string& db) {
  const storage::CheckReport r = storage::check_database(db);
  REQUIRE_FALSE(r.ok());
  const std::string fault = r.faults.front().substr(db.size() + 2);
  INFO("db check: " << r.faults.front());
  auto ctl = new_controller();
  CHECK_THROWS_WITH(host::load_taught_map(db, {}, *ctl), Catch::Contains(fault));
}

// The map the file holds, row for row.
std::string file_fingerprint(const std::string& db) {
  storage::Database d(db, storage::OpenMode::kReadOnly);
  return fingerprint(storage::MapStore(d).read_all(), storage::NetworkStore(d).read_links());
}

double real_column(const std::string& db, const std::string& sql) {
  SQLite::Database raw(db, SQLite::OPEN_READONLY);
  SQLite::Statement q(raw, sql);
  REQUIRE(q.executeStep());
  return q.getColumn(0).getDouble();
}

void exec(const std::string& db, const std::string& sql, double value) {
  SQLite::Database raw(db, SQLite::OPEN_READWRITE);
  raw.exec("PRAGMA foreign_keys = OFF");
  SQLite::Statement q(raw, sql);
  q.bind(1, value);
  REQUIRE(q.exec() == 1);
}

TEST_CASE("a sound synthetic map loads back as it was saved", "[integration]") {
  TempDir dir;
  const std::string db = saved_map(dir, "ok.db");
  CHECK(storage::check_database(db).ok());
  auto ctl = new_controller();
  REQUIRE(host::load_taught_map(db, {}, *ctl));
  CHECK(ctl->map().place_count() == 3);
  CHECK(file_fingerprint(db) == stored_fingerprint(*controller_with(synthetic_map(0), synthetic_links(0))));
}

TEST_CASE("damage db check reports is refused at load with the same words", "[integration]") {
  TempDir dir;
  const std::string db = saved_map(dir, "damaged.db");
  SECTION("a place deleted under its links (foreign keys off)") {
    SQLite::Database raw(db, SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA foreign_keys = OFF");
    raw.exec("DELETE FROM places WHERE name = 'b'");
  }
  SECTION("a place moved to x = 2.5e82 m") {
    exec(db, "UPDATE places SET x_m = ? WHERE name = 'a'", 2.5e82);
  }
  SECTION("a place at infinity") {
    exec(db, "UPDATE places SET y_m = ? WHERE name = 'a'", HUGE_VAL);
  }
  SECTION("a room transform's heading changed in one byte") {
    double theta = real_column(db, "SELECT theta_rad FROM room_transforms");
    unsigned char bytes[sizeof theta];
    std::memcpy(bytes, &theta, sizeof theta);
    bytes[1] ^= 0x40;  // a low byte of the mantissa: still a plausible heading
    std::memcpy(&theta, bytes, sizeof theta);
    REQUIRE(std::abs(theta) < 3.14);
    exec(db, "UPDATE room_transforms SET theta_rad = ?", theta);
  }
  SECTION("a place grid's origin changed in one byte") {
    double x = real_column(db, "SELECT origin_x_m FROM grids WHERE kind = 'place' ORDER BY id LIMIT 1");
    exec(db, "UPDATE grids SET origin_x_m = ? WHERE id = (SELECT id FROM grids WHERE kind = 'place' ORDER BY id LIMIT 1)",
         x + 0.125);
  }
  expect_refused_as_db_check_says(db);
}

TEST_CASE("room transforms that disagree are faults", "[integration]") {
  TempDir dir;
  const std::string db = saved_map(dir, "transforms.db");
  SECTION("a -> b and b -> a that are not inverse") {
    storage::Database d(db, storage::OpenMode::kReadWrite);
    storage::MapStore(d).write_transform({"west", "east", {-6.0, 0.0, 0.0}});
  }
  SECTION("two rooms whose grids cannot meet") {
    storage::Database d(db, storage::OpenMode::kReadWrite);
    storage::MapStore(d).write_transform({"east", "west", {80.0, 0.0, 0.0}});
  }
  expect_refused_as_db_check_says(db);
}

TEST_CASE("an adapted map is not written back over a map that changed after it was loaded",
          "[integration]") {
  TempDir dir;
  const std::string db = saved_map(dir, "adapt.db");
  auto adapted = new_controller();
  std::int64_t generation = -1;
  REQUIRE(host::load_taught_map(db, {}, *adapted, &generation));
  SECTION("taught again meanwhile (teach --replace)") {
    auto other = controller_with(synthetic_map(1), synthetic_links(1));
    host::save_taught_map(db, true, kRun, *other);
    CHECK_THROWS_WITH(host::save_room_grids(db, kRun, *adapted, generation),
                      Catch::Contains("changed after it was loaded") && Catch::Contains("not written"));
    CHECK(file_fingerprint(db) == stored_fingerprint(*other));  // the newer map, untouched
    CHECK(host::load_taught_map(db, {}, *new_controller()));
  }
  SECTION("adapted and written back by another run meanwhile") {
    auto first = new_controller();
    std::int64_t first_generation = -1;
    REQUIRE(host::load_taught_map(db, {}, *first, &first_generation));
    CHECK(first_generation == generation);
    host::save_room_grids(db, kRun, *first, first_generation);
    CHECK_THROWS_WITH(host::save_room_grids(db, kRun, *adapted, generation), Catch::Contains("changed after"));
  }
  SECTION("a room grid imported meanwhile") {
    {
      storage::Database d(db, storage::OpenMode::kReadWrite);
      storage::MapStore(d).write_room({"east", "", controller_grid("room", 77)});
    }
    CHECK_THROWS(host::save_room_grids(db, kRun, *adapted, generation));
  }
  SECTION("nothing changed: the write-back goes through") {
    host::save_room_grids(db, kRun, *adapted, generation);
    CHECK(storage::check_database(db).ok());
  }
}

// Copies of a sound map database with random bytes flipped: whenever db check finds a fault,
// loading must refuse the file (naming it); nothing may crash.
void run_corruptions(int copies, std::uint64_t seed) {
  TempDir dir;
  const std::string good = storage::test::read_bytes(saved_map(dir, "real.db"));
  hal::Rng rng(seed);
  int faulted = 0;
  for (int copy = 0; copy < copies; ++copy) {
    std::string bad = good;
    for (int flip = 0; flip < 3; ++flip) {
      const std::size_t at = 100 + rng.below(bad.size() - 100);
      bad[at] = static_cast<char>(bad[at] ^ (1u << rng.below(8)));
    }
    const std::string path = dir.file("copy" + std::to_string(copy) + ".db");
    storage::test::write_bytes(path, bad);
    const storage::CheckReport r = storage::check_database(path);
    auto ctl = new_controller();
    bool loaded = false;
    std::string refusal;
    try {
      loaded = host::load_taught_map(path, {}, *ctl);
    } catch (const std::exception& e) {
      refusal = e.what();
    }
    INFO("copy " << copy << ": " << (r.ok() ? std::string("db check ok") : r.faults.front()) << "; load: " << refusal);
    if (!r.ok()) {
      ++faulted;
      CHECK_FALSE(loaded);
      CHECK_THAT(refusal, Catch::Contains(path));
    }
  }
  CHECK(faulted >= copies / 2);
}

TEST_CASE("corrupted map databases: what db check faults is never loaded", "[integration]") {
  run_corruptions(40, 15);
}

TEST_CASE("250 corrupted map databases: what db check faults is never loaded", "[slow]") {
  run_corruptions(250, 1515);
}

}  // namespace
}  // namespace magellan::test

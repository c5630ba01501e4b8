// Damaged and foreign files: each must give an error naming the file and the problem, `db
// check` must fail on it, and nothing may crash (the asan preset runs these).
#include <catch2/catch.hpp>

#include "storage/checker.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "storage/run_store.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

constexpr std::size_t kPage = 4096;  // SQLite's default page size, which the schema keeps

void make_real_database(const std::string& path) {
  Database db(path, OpenMode::kReadWrite);
  MapStore maps(db);
  NetworkStore net(db);
  RunStore runs(db);
  Batch batch(db);
  const std::int64_t run = runs.start_run({0, "2024-05-01T10:00:00Z", "ncarai", 3, "0.1.0", ""});
  maps.write_room({"lab", "", test::sample_grid("room", 128, 128, 1)});
  maps.write_room({"hall", "", test::sample_grid("room", 128, 128, 2)});
  const char* names[] = {"desk", "door", "sink", "shelf"};
  for (int i = 0; i < 4; ++i)
    maps.write_place({names[i], i % 2 ? "hall" : "lab", {0.5 * i, 1, 0},
                      test::sample_grid("place", 128, 128, 10 + i)});
  for (int i = 0; i < 3; ++i) net.upsert_link({names[i], names[i + 1], 0.8, 0, 0});
  for (int t = 0; t < 20; ++t)
    net.apply_outcome(run, t, names[t % 3], names[t % 3 + 1],
                      t % 4 ? LinkOutcome::kSuccess : LinkOutcome::kFailure, 0.05 + 0.04 * t);
  batch.commit();
}

// Every fault names the file; returns whether any fault was found.
bool check_names_file(const std::string& path) {
  const CheckReport r = check_database(path);
  for (const std::string& f : r.faults) CHECK_THAT(f, Catch::StartsWith(path + ": "));
  return !r.ok();
}

// Opening and reading everything either works or throws a StorageError naming the file.
bool read_all_fails(const std::string& path) {
  try {
    Database db(path, OpenMode::kReadOnly);
    MapStore(db).read_all();
    NetworkStore net(db);
    for (const auto& l : net.read_links()) net.history(l.from, l.to);
    return false;
  } catch (const StorageError& e) {
    CHECK(e.file() == path);
    CHECK_THAT(e.what(), Catch::StartsWith(path + ": "));
    return true;
  }
}

struct Copy {
  std::string name;
  std::string bytes;
  std::string problem;  // what the error must say
};

TEST_CASE("bad database files give errors naming the file and the problem", "[integration]") {
  test::TempDir dir;
  const std::string real = dir.file("real.db");
  make_real_database(real);
  const std::string good = test::read_bytes(real);
  REQUIRE(good.size() > 40 * kPage);
  REQUIRE(check_database(real).ok());

  std::string zero_head = good;
  std::fill(zero_head.begin(), zero_head.begin() + 100, '\0');
  std::string zero_page = good;
  std::fill(zero_page.begin(), zero_page.begin() + kPage, '\0');
  std::string text;
  for (int i = 0; i < 200; ++i) text += "This is a text file, not a database.\n";
  const std::vector<Copy> copies = {
      {"truncated_half.db", good.substr(0, good.size() / 2 + 123), "is truncated"},
      {"truncated_page.db", good.substr(0, good.size() - kPage), "is truncated"},
      {"truncated_header.db", good.substr(0, 60), "shorter than the 100-byte header"},
      {"zero_head.db", zero_head, "is not an SQLite database"},
      {"zero_page.db", zero_page, "is not an SQLite database"},
      {"text.db", text, "is not an SQLite database"},
      {"empty.db", "", "no magellan schema"},
  };
  for (const Copy& c : copies) {
    INFO(c.name);
    const std::string path = dir.file(c.name);
    test::write_bytes(path, c.bytes);
    CHECK_THROWS_WITH(Database(path, OpenMode::kReadOnly),
                      Catch::StartsWith(path + ": ") && Catch::Contains(c.problem));
    const CheckReport r = check_database(path);
    CHECK_FALSE(r.ok());
    REQUIRE(r.faults.size() == 1);
    CHECK_THAT(r.faults[0], Catch::StartsWith(path + ": ") && Catch::Contains(c.problem));
    if (!c.bytes.empty()) {
      // Writing is refused as well, and the damaged file is left as it was.
      CHECK_THROWS_WITH(Database(path, OpenMode::kReadWrite), Catch::StartsWith(path + ": "));
      CHECK(test::read_bytes(path) == c.bytes);
    }
  }

  const std::string missing = dir.file("missing.db");
  CHECK_THROWS_WITH(Database(missing, OpenMode::kReadOnly),
                    Catch::StartsWith(missing + ": ") && Catch::Contains("no such file"));
  const CheckReport r = check_database(missing);
  REQUIRE(r.faults.size() == 1);
  CHECK(r.faults[0] == missing + ": no such file");
  CHECK_FALSE(std::filesystem::exists(missing));
}

TEST_CASE("a flipped b-tree page is reported, never crashes", "[integration]") {
  test::TempDir dir;
  const std::string real = dir.file("real.db");
  make_real_database(real);
  const std::string good = test::read_bytes(real);
  // Flip every bit of the page-type byte of each b-tree page in turn.
  int pages = 0;
  for (std::size_t page = 1; page * kPage < good.size(); ++page) {
    const auto type = static_cast<unsigned char>(good[page * kPage]);
    if (type != 0x02 && type != 0x05 && type != 0x0A && type != 0x0D) continue;  // not a b-tree page
    ++pages;
    std::string bad = good;
    bad[page * kPage] = static_cast<char>(type ^ 0xFF);
    const std::string path = dir.file("flip_" + std::to_string(page) + ".db");
    test::write_bytes(path, bad);
    INFO("page " << page + 1);
    CHECK(check_names_file(path));
    // Opening runs quick_check, so the damage is refused before anything is read, and a
    // refused file is not written to.
    CHECK(read_all_fails(path));
    CHECK_THROWS_WITH(Database(path, OpenMode::kReadWrite),
                      Catch::StartsWith(path + ": ") && Catch::Contains("quick_check"));
    CHECK(test::read_bytes(path) == bad);
  }
  CHECK(pages > 10);
}

TEST_CASE("a flipped bit inside a grid blob is reported by its owner", "[integration]") {
  test::TempDir dir;
  const std::string real = dir.file("real.db");
  make_real_database(real);
  const std::string good = test::read_bytes(real);
  const std::size_t blob = good.find("MGRD");
  REQUIRE(blob != std::string::npos);
  std::string bad = good;
  bad[blob + 200] = static_cast<char>(bad[blob + 200] ^ 0x04);
  const std::string path = dir.file("blob_flip.db");
  test::write_bytes(path, bad);
  const CheckReport r = check_database(path);
  REQUIRE(r.faults.size() == 1);
  CHECK_THAT(r.faults[0], Catch::StartsWith(path + ": grid ") &&
                              Catch::Matches(".*\\((room|place) '[a-z]+'\\): checksum mismatch.*"));
  CHECK(read_all_fails(path));
}

TEST_CASE("random bit flips are found or harmless, never a crash", "[integration]") {
  test::TempDir dir;
  const std::string real = dir.file("real.db");
  make_real_database(real);
  const std::string good = test::read_bytes(real);
  hal::Rng rng(2024);
  int detected = 0;
  constexpr int kCopies = 40;
  for (int copy = 0; copy < kCopies; ++copy) {
    std::string bad = good;
    for (int flip = 0; flip < 4; ++flip) {
      const std::size_t at = 100 + rng.below(bad.size() - 100);  // past the file header
      bad[at] = static_cast<char>(bad[at] ^ (1u << rng.below(8)));
    }
    const std::string path = dir.file("random_" + std::to_string(copy) + ".db");
    test::write_bytes(path, bad);
    const bool found = check_names_file(path);
    detected += found;
    // What the checker passes, reading passes too.
    if (!found) CHECK_FALSE(read_all_fails(path));
    else read_all_fails(path);
  }
  // Most of the file is checksummed grid data, so most flips are caught.
  CHECK(detected >= kCopies * 3 / 4);
}

}  // namespace
}  // namespace magellan::storage

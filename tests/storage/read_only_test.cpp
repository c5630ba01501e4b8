// Reading needs no write access: a database in a folder the program cannot write (a read-only
// medium, another user's files) is checked, read and exported without an -shm or -wal file
// appearing and without a byte of it changing. And a damaged header is called damaged, not
// "written by a newer magellan".
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <string>

#include "storage/checker.hpp"
#include "storage/database.hpp"
#include "storage/map_files.hpp"
#include "storage/map_store.hpp"
#include "storage/migrations.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

namespace fs = std::filesystem;

void make_map(const std::string& path) {
  Database db(path, OpenMode::kReadWrite);
  MapStore maps(db);
  Batch batch(db);
  maps.write_room({"lab", "", test::sample_grid("room", 128, 128, 1)});
  maps.write_place({"desk", "lab", {1, 2, 0}, test::sample_grid("place", 128, 128, 3)});
  batch.commit();
}

// Runs body as an unprivileged user when this test runs as root (root may write anywhere, so
// a read-only folder would not be read-only to it); returns body's message, empty on success.
std::string as_unprivileged(const std::function<std::string()>& body) {
  if (::geteuid() != 0) return body();
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    std::string m = "cannot drop privileges";
    if (::setgid(65534) == 0 && ::setuid(65534) == 0) {
      try {
        m = body();
      } catch (const std::exception& e) {
        m = e.what();
      }
    }
    if (::write(fds[1], m.data(), m.size()) < 0) _exit(2);
    _exit(0);
  }
  ::close(fds[1]);
  std::string m;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) m.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return m;
}

TEST_CASE("a database in a read-only folder is checked, read and exported", "[integration]") {
  test::TempDir dir;
  const fs::path ro = dir.path() / "ro", out = dir.path() / "out";
  fs::create_directory(ro);
  fs::create_directory(out);
  const std::string path = (ro / "map.db").string();
  make_map(path);
  REQUIRE_FALSE(fs::exists(path + "-wal"));  // checkpointed on close
  const std::string before = test::read_bytes(path);
  fs::permissions(dir.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                          fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(out, fs::perms::all);
  const std::string yaml = (out / "lab.yaml").string();
  const std::string failure = as_unprivileged([&]() -> std::string {
    const CheckReport r = check_database(path);
    if (!r.ok()) return "db check: " + r.faults.front();
    Database db(path, OpenMode::kReadOnly);
    MapStore maps(db);
    if (maps.read_all().places.size() != 1) return "read: wrong contents";
    export_map_files(maps.read_room("lab")->grid, yaml);
    return {};
  });
  fs::permissions(ro, fs::perms::owner_all);
  INFO(failure);
  CHECK(failure.empty());
  CHECK(fs::exists(yaml));
  CHECK_FALSE(fs::exists(path + "-shm"));
  CHECK_FALSE(fs::exists(path + "-wal"));
  CHECK(test::read_bytes(path) == before);
}

// The file's bytes with the 4-byte big-endian header field at offset xor'ed with mask.
void flip_header(const std::string& path, std::size_t offset, std::uint32_t mask) {
  std::string bytes = test::read_bytes(path);
  for (int i = 0; i < 4; ++i) bytes[offset + static_cast<std::size_t>(i)] ^= static_cast<char>(mask >> (24 - 8 * i));
  test::write_bytes(path, bytes);
}

TEST_CASE("a flipped bit in the header is called damage, not a newer schema or another program",
          "[unit]") {
  test::TempDir dir;
  const std::string path = dir.file("flip.db");
  make_map(path);
  SECTION("user_version") {
    flip_header(path, 60, 1u << 20);
    const std::string before = test::read_bytes(path);
    CHECK_THROWS_WITH(Database(path, OpenMode::kReadOnly),
                      Catch::Contains("damaged") && !Catch::Contains("written by a newer magellan"));
    const CheckReport r = check_database(path);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.faults.front(), Catch::Contains("damaged"));
    CHECK(test::read_bytes(path) == before);
  }
  SECTION("application_id") {
    flip_header(path, 68, 1u << 9);
    CHECK_THROWS_WITH(Database(path, OpenMode::kReadWrite),
                      Catch::Contains("damaged header") && !Catch::Contains("another program"));
  }
  SECTION("a schema version just past this program's is still a newer magellan's") {
    flip_header(path, 60, static_cast<std::uint32_t>(latest_schema_version()) ^
                              static_cast<std::uint32_t>(latest_schema_version() + 1));
    CHECK_THROWS_WITH(Database(path, OpenMode::kReadOnly), Catch::Contains("newer magellan"));
  }
}

}  // namespace
}  // namespace magellan::storage

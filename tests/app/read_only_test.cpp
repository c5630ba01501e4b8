// A database in a folder the program cannot write is still read: db check, map export and
// recognize work on it and leave no -shm or -wal beside it.
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tests/app/app_fixture.hpp"

namespace magellan::test {
namespace {

namespace fs = std::filesystem;

TEST_CASE("db check, map export and recognize read a database in a read-only folder", "[integration]") {
  AppFixture f;
  const fs::path root = fs::path(f.world()).parent_path();
  fs::create_directory(root / "ro");
  fs::create_directory(root / "out");
  const std::string db = (root / "ro" / "map.db").string();
  fs::copy_file(f.taught_db(), db);
  const std::string before = file_text(db);
  ::chmod(root.c_str(), 0755);
  ::chmod((root / "ro").c_str(), 0555);
  ::chmod((root / "out").c_str(), 0777);
  ::chmod(db.c_str(), 0444);
  const std::string yaml = (root / "out" / "shop.yaml").string();
  const ProgramRun check = run_magellan({"db", "check", "--db", db}, 60, true);
  const ProgramRun exported = run_magellan({"map", "export", "--db", db, "--room", "shop", "--out", yaml}, 60, true);
  const ProgramRun rec = run_magellan({"recognize", "--world", f.world(), "--db", db, "--trials", "1",
                                       "--people", "off"}, 60, true);
  ::chmod((root / "ro").c_str(), 0755);
  INFO(check.all() << exported.all() << rec.all());
  CHECK(check.exit_code == 0);
  CHECK(exported.exit_code == 0);
  CHECK(fs::exists(yaml));
  CHECK(rec.exit_code == 0);
  CHECK_THAT(rec.out, Catch::Contains("loaded the taught map"));
  CHECK_FALSE(fs::exists(db + "-shm"));
  CHECK_FALSE(fs::exists(db + "-wal"));
  CHECK(file_text(db) == before);
}

}  // namespace
}  // namespace magellan::test

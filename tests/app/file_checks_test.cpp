// Outputs against inputs: an output that resolves to an input is refused before any work,
// whatever the spelling (the same name, ./name, a hard or symbolic link), so no input is ever
// overwritten; outputs that cannot be written are refused before the run, and a write that
// fails (a full disk) fails the command.
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/app/app_fixture.hpp"

namespace magellan::test {
namespace {

// Runs args expecting a refusal that names the clash, with target unchanged.
void expect_refused(const std::vector<std::string>& args, const std::string& target, const std::string& words) {
  const std::string before = file_text(target);
  const ProgramRun r = run_magellan(args, 60);
  INFO(r.all());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains(words));
  CHECK(file_text(target) == before);
}

TEST_CASE("an output that is one of the inputs is refused before any work", "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db("x.db");
  const std::string w = f.world();
  const std::string same = "is the same file as";
  SECTION("recognize --json and --csv onto --db") {
    expect_refused({"recognize", "--world", w, "--db", db, "--trials", "1", "--json", db}, db, same);
    expect_refused({"recognize", "--world", w, "--db", db, "--trials", "1", "--csv", f.file("./x.db")}, db, same);
  }
  SECTION("localize --json, --csv and --registrations onto --db, with and without --adapt on") {
    const std::string hard = f.file("hard.db"), soft = f.file("soft.db");
    std::filesystem::create_hard_link(db, hard);
    std::filesystem::create_symlink(db, soft);
    const std::vector<std::string> run = {"localize", "--world", w, "--db", db, "--distance", "1"};
    auto with = [&](std::vector<std::string> extra) {
      std::vector<std::string> a = run;
      a.insert(a.end(), extra.begin(), extra.end());
      return a;
    };
    expect_refused(with({"--json", db}), db, same);
    expect_refused(with({"--adapt", "on", "--json", db}), db, same);
    expect_refused(with({"--csv", hard}), db, same);
    expect_refused(with({"--registrations", soft}), db, same);
  }
  SECTION("db check --json onto --db") {
    expect_refused({"db", "check", "--db", db, "--json", db}, db, same);
  }
  SECTION("map export --out (and the image beside it) onto --db") {
    expect_refused({"map", "export", "--db", db, "--room", "shop", "--out", db}, db, same);
    const std::string pgm_db = f.taught_db("grid.pgm");
    expect_refused({"map", "export", "--db", pgm_db, "--room", "shop", "--out", f.file("grid.yaml")},
                   pgm_db, same);
  }
  SECTION("map import --db onto --in") {
    const std::string yaml = f.file("room.yaml");
    REQUIRE(run_magellan({"map", "export", "--db", db, "--room", "shop", "--out", yaml}).exit_code == 0);
    expect_refused({"map", "import", "--db", yaml, "--room", "shop", "--in", yaml}, yaml, same);
  }
  SECTION("sim --json onto --world, teach --db onto --world") {
    expect_refused({"sim", "--world", w, "--seconds", "1", "--json", w}, w, same);
    expect_refused({"teach", "--world", w, "--db", w}, w, same);
  }
  SECTION("carmen map --out, recognize and localize --json and --csv onto --log") {
    const std::string log = f.file("scans.log");
    write_file(log, file_text(std::string(MAGELLAN_SOURCE_DIR) + "/tests/data/carmen/flaser.log"));
    expect_refused({"carmen", "map", "--log", log, "--out", log}, log, same);
    expect_refused({"carmen", "recognize", "--log", log, "--json", log}, log, same);
    expect_refused({"carmen", "localize", "--log", log, "--csv", f.file("./scans.log")}, log, same);
  }
  SECTION("experiment and navigate --json and --csv onto --db or --world") {
    expect_refused({"experiment", "--world", w, "--db", db, "--json", db}, db, same);
    expect_refused({"experiment", "--world", w, "--db", db, "--csv", w}, w, same);
    expect_refused({"navigate", "--world", w, "--db", db, "--to", "bench", "--json", db}, db, same);
  }
  SECTION("two outputs onto one file") {
    const std::string out = f.file("out.txt");
    write_file(out, "keep");
    expect_refused({"recognize", "--world", w, "--db", db, "--trials", "1", "--json", out, "--csv", out},
                   out, same);
  }
}

TEST_CASE("an output that cannot be written is refused before the run, saying why", "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db();
  SECTION("a missing folder") {
    const ProgramRun r = run_magellan({"recognize", "--world", f.world(), "--db", db, "--trials", "1",
                                       "--json", f.file("no/such/folder/r.json")});
    INFO(r.all());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("--json") && Catch::Contains("does not exist"));
    CHECK_THAT(r.out, !Catch::Contains("correct "));  // the trials never ran
  }
  SECTION("a directory") {
    const ProgramRun r = run_magellan({"sim", "--world", f.world(), "--seconds", "1", "--json", f.file("")});
    INFO(r.all());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("is a directory"));
    CHECK_THAT(r.out, !Catch::Contains("distance driven"));
  }
}

TEST_CASE("a write that fails fails the command: --csv and --json onto /dev/full", "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db();
  const std::string w = f.world();
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"recognize", "--world", w, "--db", db, "--trials", "1", "--csv", "/dev/full"},
           {"localize", "--world", w, "--db", db, "--distance", "1", "--csv", "/dev/full"},
           {"localize", "--world", w, "--db", db, "--distance", "1", "--registrations", "/dev/full"},
           {"sim", "--world", w, "--seconds", "1", "--json", "/dev/full"},
           {"db", "check", "--db", db, "--json", "/dev/full"}}) {
    const ProgramRun r = run_magellan(args);
    INFO(args[0] << ": " << r.all());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("/dev/full") && Catch::Contains("No space left on device"));
    CHECK_THAT(r.out, !Catch::Contains("wrote /dev/full"));
  }
  SECTION("the report itself onto a full standard output") {
    TempDir io;
    const pid_t pid = start_magellan({"sim", "--world", w, "--seconds", "1"}, "/dev/full", io.file("err"));
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    INFO(file_text(io.file("err")));
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    CHECK_THAT(file_text(io.file("err")), Catch::Contains("standard output"));
  }
}

TEST_CASE("localize --adapt on with a --db that holds no map fails at the start", "[integration]") {
  AppFixture f;
  for (const std::string& db : {f.file("typo.db"), f.file("missing/folder/x.db")}) {
    const ProgramRun r = run_magellan({"localize", "--world", f.world(), "--adapt", "on", "--db", db,
                                       "--distance", "20"});
    INFO(r.all());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("--adapt on") && Catch::Contains(db));
    CHECK_THAT(r.out, !Catch::Contains("distance driven"));  // nothing was driven
    CHECK_FALSE(std::filesystem::exists(db));
  }
}

}  // namespace
}  // namespace magellan::test

// Record and replay through the program (docs/replay.md): a recorded run replays with every
// tick matched, the same run twice from one seed records the same bytes, a flipped byte is
// refused naming its record, a changed option reports the first diverging tick and field, and
// a log cut short (a killed recorder) replays up to its last whole record.
#include <catch2/catch.hpp>

#include <string>

#include "tests/app/app_fixture.hpp"

namespace magellan::test {
namespace {

TEST_CASE("a run taught in memory and recorded replays with every tick matched", "[integration]") {
  AppFixture f;
  const std::string log = f.file("r.mlog");
  const ProgramRun rec = run_magellan({"localize", "--world", f.world(), "--db", f.file("none.db"), "--distance", "5",
                                       "--record", log});
  INFO(rec.all());
  REQUIRE(rec.exit_code == 0);
  CHECK_THAT(rec.out, Catch::Contains("recorded the continuous-localization run into"));
  const ProgramRun rep = run_magellan({"replay", log, "--json", f.file("r.json")});
  INFO(rep.all());
  CHECK(rep.exit_code == 0);
  CHECK_THAT(rep.out, Catch::Contains("all matched"));
  CHECK_THAT(file_text(f.file("r.json")), Catch::Contains("\"diverged\" : false"));
  const ProgramRun until = run_magellan({"replay", log, "--until", "99", "--dump", "50"});
  CHECK(until.exit_code == 0);
  CHECK_THAT(until.out, Catch::Contains("replayed 100 ticks") && Catch::Contains("snapshot after tick 50:") &&
                            Catch::Contains("ticks: 51"));
}

TEST_CASE("the same run twice from one seed records byte-identical logs", "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db();
  for (const char* name : {"a.mlog", "b.mlog"}) {
    const ProgramRun r = run_magellan({"recognize", "--world", f.world(), "--db", db, "--trials", "3", "--seed", "5",
                                       "--record", f.file(name)});
    INFO(r.all());
    REQUIRE(r.exit_code == 0);
  }
  const std::string a = file_text(f.file("a.mlog")), b = file_text(f.file("b.mlog"));
  CHECK(a.size() > 10000);
  CHECK(a == b);
  const ProgramRun rep = run_magellan({"replay", f.file("a.mlog"), "--db", db});
  INFO(rep.all());
  CHECK(rep.exit_code == 0);
}

TEST_CASE("an experiment of 3 tasks and a trip over a stored map replay with every tick matched", "[integration]") {
  AppFixture f;
  const std::string log = f.file("e.mlog");
  const ProgramRun rec = run_magellan({"experiment", "--world", "ncarai", "--tasks", "3", "--seed", "2", "--record", log});
  INFO(rec.all());
  REQUIRE(rec.exit_code == 0);
  CHECK_THAT(rec.out, Catch::Contains("recorded the run into"));
  const ProgramRun rep = run_magellan({"replay", log});
  INFO(rep.all());
  CHECK(rep.exit_code == 0);
  CHECK_THAT(rep.out, Catch::Contains("experiment of ncarai") && Catch::Contains("all matched"));

  // A trip learns into its database: the file after the run is not the map the run loaded.
  const std::string db = f.file("lab.db"), before = f.file("lab_before.db"), trip = f.file("t.mlog");
  REQUIRE(run_magellan({"teach", "--world", "ncarai", "--db", db}).exit_code == 0);
  write_file(before, file_text(db));
  const ProgramRun nav = run_magellan({"navigate", "--world", "ncarai", "--db", db, "--to", "office_west",
                                       "--record", trip});
  INFO(nav.all());
  REQUIRE(nav.exit_code == 0);
  const ProgramRun changed = run_magellan({"replay", trip});
  INFO(changed.all());
  CHECK(changed.exit_code != 0);
  CHECK_THAT(changed.err, Catch::Contains("is not the one the log's run loaded") &&
                              Catch::Contains("a copy taken before the run"));
  const ProgramRun same = run_magellan({"replay", trip, "--db", before});
  INFO(same.all());
  CHECK(same.exit_code == 0);
  CHECK_THAT(same.out, Catch::Contains("all matched"));
}

TEST_CASE("a flipped byte, a changed option and a cut log are each reported", "[integration]") {
  AppFixture f;
  const std::string db = f.taught_db();
  const std::string log = f.file("r.mlog");
  REQUIRE(run_magellan({"recognize", "--world", f.world(), "--db", db, "--trials", "1", "--record", log}).exit_code == 0);
  const std::string bytes = file_text(log);

  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x01);
  write_file(f.file("flipped.mlog"), flipped);
  const ProgramRun bad = run_magellan({"replay", f.file("flipped.mlog"), "--db", db});
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("record ") && Catch::Contains("CRC mismatch"));

  const ProgramRun changed = run_magellan({"replay", log, "--db", db, "--set", "sweep.laser_sets=30", "--json", f.file("d.json")});
  CHECK(changed.exit_code == 1);
  CHECK_THAT(changed.out, Catch::Contains("controller option sweep.laser_sets differs"));
  CHECK_THAT(changed.err, Catch::Matches(".*tick [0-9]+ diverges: [a-z_.]+ recorded .*, replayed .*\n"));
  CHECK_THAT(file_text(f.file("d.json")), Catch::Contains("\"first_divergence\""));

  write_file(f.file("cut.mlog"), bytes.substr(0, bytes.size() - 100));
  const ProgramRun cut = run_magellan({"replay", f.file("cut.mlog"), "--db", db});
  INFO(cut.all());
  CHECK(cut.exit_code == 0);
  CHECK_THAT(cut.out, Catch::Contains("all matched") && Catch::Contains("ends inside record"));

  const ProgramRun other_map = run_magellan({"replay", log, "--db", f.file("none.db")});
  CHECK(other_map.exit_code == 1);
  CHECK_THAT(other_map.err, Catch::Contains("none.db"));
  for (const std::string& foreign : {f.world(), db}) {
    const ProgramRun r = run_magellan({"replay", foreign});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("not a replay log"));
  }
}

TEST_CASE("the replay log of --record may not be one of the inputs", "[integration]") {
  AppFixture f;
  const ProgramRun r = run_magellan({"recognize", "--world", f.world(), "--db", f.file("none.db"), "--record", f.world()});
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.err, Catch::Contains("--record"));
}

}  // namespace
}  // namespace magellan::test

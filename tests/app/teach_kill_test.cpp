// The program itself killed while teaching: `magellan teach --replace` killed at a random
// moment leaves the old map or the new one, whole (db check passes, recognize loads it); a
// first `magellan teach` killed leaves no map, or one db check calls unfinished, and teaching
// again needs no --replace. (tests/storage/crash_safety_test.cpp kills the writes themselves
// hundreds of times; here the whole program, a few times.)
#include <signal.h>
#include <sys/wait.h>
#include <time.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <iostream>
#include <string>

#include "hal/rng.hpp"
#include "tests/app/app_fixture.hpp"

namespace magellan::test {
namespace {

// Starts args and kills the program after delay_us (it may have finished by then).
void run_and_kill(const std::vector<std::string>& args, long delay_us, const TempDir& io) {
  const pid_t pid = start_magellan(args, io.file("out"), io.file("err"));
  timespec ts{delay_us / 1000000, (delay_us % 1000000) * 1000};
  ::nanosleep(&ts, nullptr);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

bool loads_as(const std::string& world, const std::string& db) {
  const ProgramRun r = run_magellan({"recognize", "--world", world, "--db", db, "--trials", "1", "--people", "off"});
  return r.exit_code == 0 && r.out.find("loaded the taught map") != std::string::npos;
}

void replace_kills(int kills, std::uint64_t seed) {
  TempDir dir;
  const std::string a = dir.file("a.toml"), b = dir.file("b.toml"), db = dir.file("map.db");
  write_file(a, tiny_world("shop", "bench", "door"));
  write_file(b, tiny_world("shop", "desk", "window"));
  const ProgramRun first = run_magellan({"teach", "--world", a, "--db", db, "--people", "off"});
  REQUIRE(first.exit_code == 0);
  // Kills spread over a whole teach and a little after, however fast this build runs.
  const auto span_us = static_cast<std::uint64_t>(first.seconds * 1.2e6) + 1;
  hal::Rng rng(seed);
  bool holds_a = true;
  int old_map = 0, new_map = 0;
  for (int k = 0; k < kills; ++k) {
    const std::string next = holds_a ? b : a;
    const auto delay_us = static_cast<long>(rng.below(span_us));
    run_and_kill({"teach", "--world", next, "--db", db, "--replace", "--people", "off"}, delay_us, dir);
    const ProgramRun check = run_magellan({"db", "check", "--db", db});
    INFO("kill " << k << " after " << delay_us << " us: " << check.all());
    REQUIRE(check.exit_code == 0);
    const bool old_loads = loads_as(holds_a ? a : b, db), new_loads = loads_as(next, db);
    REQUIRE(old_loads != new_loads);  // one map, whole, of one world
    if (new_loads) {
      ++new_map;
      holds_a = !holds_a;
    } else {
      ++old_map;
    }
  }
  std::cout << "teach --replace killed " << kills << " times: " << old_map << " left the old map, " << new_map
            << " the new one\n";
}

TEST_CASE("magellan teach --replace killed at random moments leaves a whole map", "[integration]") {
  replace_kills(10, 77);
}

TEST_CASE("magellan teach --replace killed 100 times leaves a whole map", "[slow]") {
  replace_kills(100, 7777);
}

TEST_CASE("a first magellan teach killed leaves no map that passes for one", "[integration]") {
  AppFixture f;
  const ProgramRun whole = run_magellan({"teach", "--world", f.world(), "--db", f.file("t.db"), "--people", "off"});
  REQUIRE(whole.exit_code == 0);
  const auto span_us = static_cast<std::uint64_t>(whole.seconds * 1.2e6) + 1;
  hal::Rng rng(88);
  for (int k = 0; k < 8; ++k) {
    TempDir dir;
    const std::string w = dir.file("w.toml"), db = dir.file("map.db");
    write_file(w, tiny_world());
    const auto delay_us = static_cast<long>(rng.below(span_us));
    run_and_kill({"teach", "--world", w, "--db", db, "--people", "off"}, delay_us, dir);
    const ProgramRun check = run_magellan({"db", "check", "--db", db});
    INFO("kill " << k << " after " << delay_us << " us: " << check.all());
    // A sound file holds the whole map (the teach finished) or none at all (killed between
    // creating the schema and starting the map); anything else db check must call unfinished.
    const bool finished = check.exit_code == 0 && loads_as(w, db);
    if (check.exit_code == 0)
      CHECK((finished || check.out.find(" 0 rooms, 0 places") != std::string::npos));
    else if (std::filesystem::exists(db) && std::filesystem::file_size(db) > 0)
      CHECK_THAT(check.out, Catch::Contains("unfinished") || Catch::Contains("no magellan schema"));
    if (finished) continue;  // a whole map is kept: a teach without --replace would refuse
    // Teaching again, without --replace, makes a whole map.
    const ProgramRun again = run_magellan({"teach", "--world", w, "--db", db, "--people", "off"});
    INFO(again.all());
    CHECK(again.exit_code == 0);
    CHECK(run_magellan({"db", "check", "--db", db}).exit_code == 0);
    CHECK(loads_as(w, db));
  }
}

}  // namespace
}  // namespace magellan::test

// World inputs the program must refuse at load, with file:line and without crashing: a room
// name longer than the controller holds (localize used to crash on it, teach to cut it), a
// directory, an endless device, a FIFO.
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tests/app/app_fixture.hpp"

namespace magellan::test {
namespace {

TEST_CASE("a room name of 40 characters is refused at load by every command, with file:line",
          "[integration]") {
  AppFixture f;
  const std::string w = f.file("long.toml");
  write_file(w, tiny_world(std::string(40, 'r')));
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"teach", "--world", w, "--db", f.file("long.db"), "--people", "off"},
           {"localize", "--world", w, "--db", f.file("none.db"), "--distance", "5"},
           {"recognize", "--world", w, "--db", f.file("none.db"), "--trials", "1"}}) {
    const ProgramRun r = run_magellan(args, 60);
    INFO(args[0] << ": " << r.all());
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains(w + ":") && Catch::Contains("at most 39 bytes"));
  }
  CHECK_FALSE(std::filesystem::exists(f.file("long.db")));
}

TEST_CASE("a directory, a device or a FIFO as --world is refused at once, saying what it is",
          "[integration]") {
  AppFixture f;
  std::filesystem::create_directory(f.file("dir.toml"));
  const std::string fifo = f.file("fifo.toml");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  struct Case {
    std::string world, words;
  };
  for (const Case& c : {Case{f.file("dir.toml"), "is a directory"}, Case{"/dev/zero", "character device"},
                        Case{fifo, "FIFO"}}) {
    const ProgramRun r = run_magellan({"sim", "--world", c.world, "--seconds", "1"}, 20);
    INFO(c.world << ": " << r.all());
    CHECK_FALSE(r.timed_out);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains(c.words) && !Catch::Contains("missing key") &&
                          !Catch::Contains("bad_alloc"));
  }
}

}  // namespace
}  // namespace magellan::test

// What a world file may not hold, each refused at load with file:line: names longer than the
// controller keeps or holding NUL, numbers that are NaN, infinite, out of range or integers
// too large to read exactly, tours that go nowhere. And the messages say what is wrong in
// plain numbers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "hal/io/config_error.hpp"
#include "hal/sim/world.hpp"
#include "tests/support/temp_dir.hpp"

namespace magellan::hal::sim {
namespace {

using hal::io::ConfigError;

// One room with two places, a link, a viewpoint, furniture, a person and a tour.
const std::string kWorld = R"(name = "limits"
start = [1.5, 2.0, 0]
tour = [[1.5, 2.0], [3.5, 2.0]]

[[wall]]
points = [[0, 0], [5, 0], [5, 4], [0, 4]]
closed = true

[[furniture]]
name = "crate"
pose = [4.2, 3.3, 0]
size = [0.8, 0.6]

[[room]]
name = "shop"
outline = [[0, 0], [5, 0], [5, 4], [0, 4]]
frame = [2.5, 2.0, 0]

[[place]]
name = "bench"
room = "shop"
pose = [1.5, 2.0, 0]

[[place]]
name = "door"
room = "shop"
pose = [3.5, 1.5, 90]

[[link]]
from = "bench"
to = "door"

[[viewpoint]]
room = "shop"
pose = [2.5, 2.0, 0]

[[person]]
name = "visitor"
path = [[1.0, 1.0], [4.0, 1.0]]
speed = 0.8
)";

std::string edit(const std::string& from, const std::string& to) {
  std::string out = kWorld;
  const std::size_t at = out.find(from);
  REQUIRE(at != std::string::npos);
  out.replace(at, from.size(), to);
  return out;
}

// kWorld with every occurrence of from replaced (a renamed room and the places naming it).
std::string edit_all(const std::string& from, const std::string& to) {
  std::string out = kWorld;
  for (std::size_t at = out.find(from); at != std::string::npos; at = out.find(from, at + to.size()))
    out.replace(at, from.size(), to);
  return out;
}

int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// Parsing text must fail at the line holding marker, with a message containing words.
std::string expect_error(const std::string& text, const std::string& marker, const std::string& words) {
  try {
    parse_world(text, "w.toml", ".");
  } catch (const ConfigError& e) {
    INFO(e.what());
    CHECK(e.line() == line_of(text, marker));
    CHECK_THAT(e.what(), Catch::StartsWith("w.toml:" + std::to_string(line_of(text, marker)) + ": ") &&
                             Catch::Contains(words));
    return e.what();
  }
  FAIL("loaded; expected an error at '" << marker << "' about " << words);
  return {};
}

TEST_CASE("the base world of these tests loads", "[unit]") {
  const World w = parse_world(kWorld, "w.toml", ".");
  CHECK(w.places.size() == 2);
  CHECK(w.furniture.size() == 1);
}

TEST_CASE("room and place names longer than the controller holds are refused at load", "[unit]") {
  const std::string n39(39, 'r'), n40(40, 'r');
  CHECK(parse_world(edit_all("\"shop\"", "\"" + n39 + "\""), "w.toml", ".").rooms.front().name == n39);
  expect_error(edit_all("\"shop\"", "\"" + n40 + "\""), n40, "at most 39 bytes");
  expect_error(edit("name = \"bench\"", "name = \"" + std::string(45, 'p') + "\""), std::string(45, 'p'),
               "at most 39 bytes");
  // Counted in bytes, as the controller stores them: 20 two-byte letters are 40 bytes.
  std::string wide;
  for (int i = 0; i < 20; ++i) wide += "\xC3\xA9";
  expect_error(edit("name = \"door\"", "name = \"" + wide + "\""), wide, "at most 39 bytes");
}

TEST_CASE("NUL and control characters in names are refused", "[unit]") {
  expect_error(edit("name = \"bench\"", "name = \"ben\\u0000ch\""), "ben\\u0000ch", "NUL");
  expect_error(edit("name = \"crate\"", "name = \"cr\\u0000ate\""), "cr\\u0000ate", "NUL");
  expect_error(edit("name = \"shop\"", "name = \"sh\\top\""), "sh\\top", "control character");
  expect_error(edit("from = \"bench\"", "from = \"bench\\u0000\""), "bench\\u0000", "NUL");
}

TEST_CASE("NaN and infinity anywhere in a world file are refused with file:line", "[unit]") {
  expect_error(edit("pose = [4.2, 3.3, 0]", "pose = [nan, 3.3, 90]"), "[nan, 3.3, 90]", "finite");
  expect_error(edit("pose = [1.5, 2.0, 0]\n\n[[place]]\nname = \"door\"", "pose = [1.5, 2.0, inf]\n\n[[place]]\nname = \"door\""),
               "[1.5, 2.0, inf]", "finite");
  expect_error(edit("size = [0.8, 0.6]", "size = [-nan, 0.6]"), "[-nan, 0.6]", "finite");
  expect_error(edit("frame = [2.5, 2.0, 0]", "frame = [2.5, -inf, 0]"), "[2.5, -inf, 0]", "finite");
  expect_error(edit("[[0, 0], [5, 0], [5, 4], [0, 4]]\nclosed", "[[0, 0], [5, nan], [5, 4], [0, 4]]\nclosed"),
               "[5, nan]", "finite");
  expect_error(edit("tour = [[1.5, 2.0], [3.5, 2.0]]", "tour = [[1.5, 2.0], [inf, 2.0]]"), "tour = ", "finite");
  expect_error(edit("speed = 0.8", "speed = nan"), "speed = nan", "finite");
  expect_error(edit("to = \"door\"", "to = \"door\"\nconfidence = nan"), "confidence = nan", "finite");
}

TEST_CASE("headings beyond a turn and integers beyond 2^53 are refused, not wrapped or read as 0",
          "[unit]") {
  expect_error(edit("pose = [4.2, 3.3, 0]", "pose = [4.2, 3.3, 1e9]"), "[4.2, 3.3, 1e9]", "out of range");
  expect_error(edit("pose = [4.2, 3.3, 0]", "pose = [4.2, 3.3, 9007199254740993]"), "9007199254740993",
               "too large");
  expect_error(edit("size = [0.8, 0.6]", "size = [0.8, 18014398509481984]"), "18014398509481984", "too large");
  expect_error(edit("[[0, 0], [5, 0], [5, 4], [0, 4]]\nclosed", "[[0, 0], [9007199254740993, 0], [5, 4], [0, 4]]\nclosed"),
               "9007199254740993", "too large");
  // The largest exact integer is still a number (here far out of range).
  expect_error(edit("pose = [4.2, 3.3, 0]", "pose = [9007199254740992, 3.3, 0]"), "9007199254740992",
               "out of range");
}

TEST_CASE("a tour whose consecutive points coincide is refused", "[unit]") {
  expect_error(edit("tour = [[1.5, 2.0], [3.5, 2.0]]", "tour = [[1.5, 2.0], [1.5, 2.0]]"), "tour = ",
               "repeats tour point 1");
}

TEST_CASE("a floor plan placed beyond the world's bound is refused at its line", "[unit]") {
  test::TempDir dir;
  std::string pgm = "P5 2 2 255\n";
  pgm += std::string(4, '\0');
  std::ofstream(dir.file("far.pgm"), std::ios::binary) << pgm;
  std::ofstream(dir.file("far.yaml")) << "image: far.pgm\nresolution: 0.5\norigin: [1e308, 0.0, 0.0]\n";
  const std::string text = edit("[[wall]]", "[floor_plan]\nyaml = \"far.yaml\"\n\n[[wall]]");
  std::ofstream(dir.file("w.toml")) << text;
  try {
    load_world(dir.file("w.toml"));
    FAIL("a floor plan at 1e308 m loaded");
  } catch (const ConfigError& e) {
    CHECK(e.line() == line_of(text, "yaml = "));
    CHECK_THAT(e.what(), Catch::Contains("1e+308") && Catch::Contains("origin"));
  }
}

TEST_CASE("world file messages give numbers short and exact enough to act on", "[unit]") {
  SECTION("1e308 reads as 1e+308, not as 309 digits") {
    const std::string m = expect_error(edit("pose = [4.2, 3.3, 0]", "pose = [1e308, 3.3, 0]"), "1e308", "out of range");
    CHECK_THAT(m, Catch::Contains("1e+308"));
    CHECK(m.size() < 200);
  }
  SECTION("a clearance just under the limit is not shown as the limit") {
    // The bench 0.2499 m from the west wall.
    const std::string m = expect_error(edit("pose = [1.5, 2.0, 0]\n\n[[place]]\nname = \"door\"",
                                            "pose = [0.2499, 2.0, 0]\n\n[[place]]\nname = \"door\""),
                                       "[0.2499, 2.0, 0]", "keep at least 0.25 m");
    CHECK_THAT(m, Catch::Contains("is 0.2499 m"));
  }
}

}  // namespace
}  // namespace magellan::hal::sim

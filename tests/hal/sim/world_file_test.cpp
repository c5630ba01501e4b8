#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "hal/io/config_error.hpp"
#include "hal/sim/world.hpp"

namespace magellan::hal::sim {
namespace {

namespace fs = std::filesystem;
using hal::io::ConfigError;

// Two rooms split by a partition with a 1.2 m doorway; every section of the format once.
const std::string kWorld = R"(name = "two_rooms"
description = "a test world"
start = [1.0, 1.0, 90]
tour = [[1.0, 1.0], [1.0, 3.0], [4.0, 3.0], [6.5, 3.0]]

[[wall]]
points = [[0, 0], [8, 0], [8, 5], [0, 5]]
closed = true

[[wall]]
points = [[5, 0], [5, 2.4]]

[[wall]]
points = [[5, 3.6], [5, 5]]

[[door]]
name = "partition_door"
span = [[5, 2.4], [5, 3.6]]

[[furniture]]
name = "desk"
pose = [2.5, 4.4, 0]
size = [1.6, 0.8]

[[room]]
name = "west"
outline = [[0, 0], [5, 0], [5, 5], [0, 5]]
frame = [2.5, 2.5, 90]

[[room]]
name = "east"
outline = [[5, 0], [8, 0], [8, 5], [5, 5]]
frame = [6.5, 2.5, 0]
description = "the small one"

[[place]]
name = "a"
room = "west"
pose = [3.8, 3.0, 0]

[[place]]
name = "b"
room = "east"
pose = [6.2, 3.0, 180]

[[place]]
name = "c"
room = "east"
pose = [7.2, 1.2, 0]

[[link]]
from = "a"
to = "b"
confidence = 0.8
bidirectional = false

[[link]]
from = "b"
to = "a"
bidirectional = false

[[link]]
from = "b"
to = "c"

[[viewpoint]]
room = "west"
pose = [2.0, 2.0, 0]

[[person]]
name = "walker"
path = [[1, 1.5], [4, 1.5]]
speed = 0.8
pause = 2

[[task]]
from = "a"
to = "b"

[[layout]]
name = "moved"

[[layout.move]]
furniture = "desk"
pose = [1.5, 4.4, 0]

[[layout.add]]
name = "box"
pose = [7.0, 4.3, 0]
size = [0.5, 0.4]
)";

// 1-based number of the first line of text containing needle (0 when absent).
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// kWorld with the first occurrence of from replaced by to.
std::string edit(const std::string& from, const std::string& to, const std::string& base = kWorld) {
  const std::size_t at = base.find(from);
  REQUIRE(at != std::string::npos);
  std::string out = base;
  out.replace(at, from.size(), to);
  return out;
}

// Parses text expecting a ConfigError at the line holding marker, mentioning message.
void expect_error(const std::string& text, const std::string& marker, const std::string& message) {
  const int line = line_of(text, marker);
  REQUIRE(line > 0);
  try {
    parse_world(text, "test.toml", ".");
    FAIL("no error; expected one at line " << line << " about " << message);
  } catch (const ConfigError& e) {
    INFO(e.what());
    CHECK(e.file() == "test.toml");
    CHECK(e.line() == line);
    CHECK_THAT(e.what(), Catch::StartsWith("test.toml:" + std::to_string(line) + ": ") &&
                             Catch::Contains(message));
  }
}

TEST_CASE("a world file parses into the world model", "[unit]") {
  const World w = parse_world(kWorld, "test.toml", ".");
  CHECK(w.name == "two_rooms");
  CHECK(w.description == "a test world");
  CHECK(w.source == "test.toml");
  CHECK(w.walls.size() == 4 + 1 + 1);  // the closed outline has four sides
  CHECK(w.start.theta == Approx(hal::kPi / 2));
  REQUIRE(w.rooms.size() == 2);
  CHECK(w.rooms[1].description == "the small one");
  CHECK(w.rooms[0].frame.theta == Approx(hal::kPi / 2));
  REQUIRE(w.places.size() == 3);
  CHECK(w.places[1].pose.theta == Approx(-hal::kPi));  // 180 deg wraps into [-pi, pi)
  // Place a in the west room's frame: the frame is at (2.5, 2.5) turned 90 degrees.
  const Pose2 a = w.place_in_room_frame(w.places[0]);
  CHECK(a.x == Approx(0.5));
  CHECK(a.y == Approx(-1.3));
  CHECK(a.theta == Approx(-hal::kPi / 2));
  REQUIRE(w.links.size() == 3);
  CHECK(w.links[0].confidence == 0.8);
  CHECK_FALSE(w.links[0].bidirectional);
  CHECK(w.links[1].confidence == 0.5);  // default
  CHECK_FALSE(w.links[1].bidirectional);
  CHECK(w.links[2].bidirectional);      // default
  REQUIRE(w.doors.size() == 1);
  CHECK_FALSE(w.doors[0].closed);
  REQUIRE(w.people.size() == 1);
  CHECK(w.people[0].speed_mps == 0.8);
  CHECK(w.people[0].pause_s == 2.0);
  CHECK(w.people[0].radius_m == 0.25);
  CHECK_FALSE(w.people[0].loop);
  REQUIRE(w.furniture.size() == 1);
  CHECK(w.furniture[0].length_m == 1.6);
  CHECK(w.furniture[0].width_m == 0.8);
  CHECK(w.tasks.size() == 1);
  CHECK(w.viewpoints.size() == 1);
  CHECK(w.tour.size() == 4);
  const Layout* l = w.find_layout("moved");
  REQUIRE(l);
  REQUIRE(l->moves.size() == 1);
  REQUIRE(l->moves[0].pose);
  CHECK(l->moves[0].pose->x == 1.5);
  REQUIRE(l->added.size() == 1);
  CHECK(l->added[0].name == "box");
  CHECK(l->added[0].width_m == 0.4);
}

TEST_CASE("world file faults carry the file and the line at fault", "[unit]") {
  SECTION("missing key: reported at the table that lacks it") {
    expect_error(edit("pose = [6.2, 3.0, 180]\n", ""), "[[place]]\nname = \"b\"",
                 "missing key 'pose'");
    expect_error(edit("name = \"two_rooms\"\n", ""), "description", "missing key 'name'");
  }
  SECTION("wrong type") {
    expect_error(edit("confidence = 0.8", "confidence = \"high\""), "confidence = \"high\"",
                 "'confidence' must be a number");
  }
  SECTION("a place naming an unknown room") {
    expect_error(edit("room = \"east\"\npose = [6.2", "room = \"kitchen\"\npose = [6.2"),
                 "room = \"kitchen\"", "unknown room 'kitchen'");
  }
  SECTION("unknown key") {
    expect_error(edit("pause = 2", "pause = 2\nradious = 0.3"), "radious", "unknown key 'radious'");
  }
  SECTION("duplicate name") {
    expect_error(edit("name = \"b\"", "name = \"a\""), "name = \"a\"\nroom = \"east\"",
                 "duplicate place name 'a'");
  }
  SECTION("TOML syntax") {
    expect_error(edit("speed = 0.8", "speed = 0.8.1"), "speed = 0.8.1", "TOML syntax error");
  }
  SECTION("out of range") {
    expect_error(edit("confidence = 0.8", "confidence = 1.5"), "confidence = 1.5", "out of range");
    expect_error(edit("confidence = 0.8", "confidence = 0"), "confidence = 0", "above 0");
    expect_error(edit("size = [1.6, 0.8]", "size = [1.6, -0.8]"), "size = [1.6, -0.8]", "out of range");
    expect_error(edit("speed = 0.8", "speed = 0"), "speed = 0", "out of range");
  }
  SECTION("links and tasks must name known places") {
    expect_error(edit("to = \"b\"\nconfidence", "to = \"q\"\nconfidence"), "to = \"q\"", "unknown place 'q'");
    expect_error(edit("[[task]]\nfrom = \"a\"", "[[task]]\nfrom = \"z\""), "from = \"z\"", "unknown place 'z'");
  }
  SECTION("a layout naming unknown furniture") {
    expect_error(edit("furniture = \"desk\"", "furniture = \"sofa\""), "furniture = \"sofa\"",
                 "unknown furniture 'sofa'");
  }
  SECTION("a viewpoint naming an unknown room") {
    expect_error(edit("room = \"west\"\npose = [2.0", "room = \"attic\"\npose = [2.0"),
                 "room = \"attic\"", "unknown room 'attic'");
  }
  SECTION("spots outside their room, inside furniture or against a wall") {
    expect_error(edit("pose = [3.8, 3.0, 0]", "pose = [5.8, 3.0, 0]"), "pose = [5.8, 3.0, 0]",
                 "not inside room 'west'");
    expect_error(edit("pose = [3.8, 3.0, 0]", "pose = [2.6, 4.5, 0]"), "pose = [2.6, 4.5, 0]",
                 "inside furniture 'desk'");
    expect_error(edit("pose = [3.8, 3.0, 0]", "pose = [4.85, 1.0, 0]"), "pose = [4.85, 1.0, 0]",
                 "0.15 m from a wall");
    expect_error(edit("pose = [2.0, 2.0, 0]", "pose = [0.1, 2.0, 0]"), "pose = [0.1, 2.0, 0]",
                 "viewpoint");
    expect_error(edit("start = [1.0, 1.0, 90]", "start = [9.0, 1.0, 90]"), "start = ",
                 "not inside any room");
  }
  SECTION("a room too big for its 15.24 m grid") {
    expect_error(edit("frame = [6.5, 2.5, 0]", "frame = [-2.0, 2.5, 0]"), "[[5, 0], [8, 0]",
                 "does not fit");
  }
  SECTION("a tour leg without a 1 m corridor") {
    // The leg from (4, 3) to (6.5, 3.9) passes 0.23 m from the doorway's upper jamb.
    expect_error(edit("[6.5, 3.0]]", "[6.5, 3.9]]"), "tour = ", "corridor");
  }
  SECTION("a layout that puts furniture on a place") {
    expect_error(edit("pose = [1.5, 4.4, 0]", "pose = [3.8, 3.4, 0]"), "[[layout.move]]",
                 "within 0.25 m of place 'a'");
  }
  SECTION("a person walking through a wall") {
    expect_error(edit("path = [[1, 1.5], [4, 1.5]]", "path = [[1, 1.5], [6, 1.5]]"), "path = ",
                 "walks through a wall");
  }
  SECTION("duplicate links and tasks") {
    // c -> b repeats the bidirectional link b -> c.
    expect_error(edit("[[task]]", "[[link]]\nfrom = \"c\"\nto = \"b\"\n\n[[task]]"),
                 "[[link]]\nfrom = \"c\"", "duplicate link");
    expect_error(edit("[[layout]]", "[[task]]\nfrom = \"a\"\nto = \"b\"\n\n[[layout]]"),
                 "[[task]]\nfrom = \"a\"\nto = \"b\"\n\n[[layout]]", "duplicate task");
  }
}

struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / ("magellan_world_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path / name, std::ios::binary) << bytes;
    return (path / name).string();
  }
};

TEST_CASE("a floor plan adds its walls, placed by its pose", "[unit]") {
  TempDir dir;
  // 4 x 2 pixels, the two left columns occupied: one 1 m x 2 m block at 0.5 m per pixel.
  std::string pgm = "P5 4 2 255\n";
  for (int i = 0; i < 8; ++i) pgm.push_back(static_cast<char>((i % 4) < 2 ? 0 : 254));
  dir.write("plan.pgm", pgm);
  dir.write("plan.yaml", "image: plan.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n");
  const std::string text = edit("[[wall]]", "[floor_plan]\nyaml = \"plan.yaml\"\npose = [6.5, 4.0, 0]\n\n[[wall]]");
  const std::string path = dir.write("world.toml", text);
  const World w = load_world(path);
  REQUIRE(w.walls.size() == 6 + 4);
  double minx = 1e9, maxx = -1e9, miny = 1e9, maxy = -1e9;
  for (std::size_t i = 0; i < 4; ++i)
    for (const Vec2 p : {w.walls[i].a, w.walls[i].b}) {
      minx = std::min(minx, p.x), maxx = std::max(maxx, p.x);
      miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
    }
  CHECK(minx == Approx(6.5));
  CHECK(maxx == Approx(7.5));
  CHECK(miny == Approx(4.0));
  CHECK(maxy == Approx(5.0));
}

TEST_CASE("floor plan faults name the file at fault", "[unit]") {
  TempDir dir;
  SECTION("a missing YAML is reported at the world file's line") {
    const std::string text = edit("[[wall]]", "[floor_plan]\nyaml = \"nowhere.yaml\"\n\n[[wall]]");
    const std::string path = dir.write("world.toml", text);
    try {
      load_world(path);
      FAIL("no error");
    } catch (const ConfigError& e) {
      CHECK(e.file() == path);
      CHECK(e.line() == line_of(text, "yaml = "));
      CHECK_THAT(e.what(), Catch::Contains("nowhere.yaml"));
    }
  }
  SECTION("a malformed PGM is reported against the image") {
    dir.write("plan.yaml", "image: plan.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n");
    const std::string pgm = dir.write("plan.pgm", "P5 4 2 255\n\x01\x02");
    const std::string path =
        dir.write("world.toml", edit("[[wall]]", "[floor_plan]\nyaml = \"plan.yaml\"\n\n[[wall]]"));
    try {
      load_world(path);
      FAIL("no error");
    } catch (const ConfigError& e) {
      CHECK(e.file() == pgm);
      CHECK_THAT(e.what(), Catch::StartsWith(pgm + ": ") && Catch::Contains("truncated"));
    }
  }
}

TEST_CASE("the example world in docs/worlds.md loads", "[unit]") {
  std::ifstream in(std::string(MAGELLAN_SOURCE_DIR) + "/docs/worlds.md");
  REQUIRE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t section = doc.find("\n## Example");
  REQUIRE(section != std::string::npos);
  const std::size_t begin = doc.find("```toml\n", section);
  REQUIRE(begin != std::string::npos);
  const std::size_t end = doc.find("```", begin + 8);
  REQUIRE(end != std::string::npos);
  const World w = parse_world(doc.substr(begin + 8, end - begin - 8), "docs/worlds.md example", ".");
  CHECK(w.name == "two_rooms");
  CHECK(w.rooms.size() == 2);
  CHECK(w.places.size() == 2);
  CHECK(w.links.size() == 1);
  CHECK(w.viewpoints.size() == 2);
  CHECK(w.people.size() == 1);
  CHECK(w.tasks.size() == 1);
  CHECK(w.tour.size() == 4);
  REQUIRE(w.find_layout("bench_moved"));
  CHECK(w.find_layout("bench_moved")->added.size() == 1);
}

TEST_CASE("load_world tells files from built-in names", "[unit]") {
  TempDir dir;
  const std::string path = dir.write("mine.toml", kWorld);
  CHECK(load_world(path).name == "two_rooms");
  CHECK_THROWS_WITH(load_world((dir.path / "absent.toml").string()),
                    Catch::Contains("absent.toml") && Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(load_world("atlantis"),
                    Catch::Contains("atlantis") && Catch::Contains("ncarai") && Catch::Contains("stanford"));
  const World w = load_world("ncarai");
  CHECK(w.source == "assets/worlds/ncarai.toml");
}

}  // namespace
}  // namespace magellan::hal::sim

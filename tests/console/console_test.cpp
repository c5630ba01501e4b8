// The console end to end: magellan-console runs a script under a display (xvfb-run), writes
// what it taught to the database and a screenshot, which the tests decode and look into.
#include <catch2/catch.hpp>
#include <stb_image.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "tests/support/temp_dir.hpp"

using namespace magellan;

namespace {

struct Run {
  int status = -1;
  std::string output;
};

// Runs the console with these arguments; its output (both streams) is kept.
Run console(const test::TempDir& dir, const std::string& args) {
  if (!std::getenv("DISPLAY")) FAIL("no X display: run the gui tests under Xvfb, `xvfb-run -a ctest --preset default -L gui`");
  const std::string out = dir.file("console.out");
  const std::string cmd = std::string(MAGELLAN_CONSOLE_PROGRAM) + " " + args + " > " + out + " 2>&1";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(out);
  std::ostringstream text;
  text << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  explicit Image(const std::string& path) {
    int n = 0;
    unsigned char* p = stbi_load(path.c_str(), &width, &height, &n, 3);
    if (!p) return;
    rgb.assign(p, p + static_cast<std::size_t>(width) * height * 3);
    stbi_image_free(p);
  }
  // Distinct colours (to 4 bits a channel) and the spread of brightness over the middle of a
  // region given as fractions of the image.
  std::pair<std::size_t, double> variety(double x0, double y0, double x1, double y1) const {
    std::set<int> colours;
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int y = static_cast<int>(y0 * height); y < static_cast<int>(y1 * height); ++y)
      for (int x = static_cast<int>(x0 * width); x < static_cast<int>(x1 * width); ++x) {
        const unsigned char* c = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
        colours.insert((c[0] >> 4) << 8 | (c[1] >> 4) << 4 | (c[2] >> 4));
        const double l = 0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2];
        sum += l;
        sum2 += l * l;
        ++n;
      }
    const double mean = sum / n;
    return {colours.size(), std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
  }
};

// The default layout (console/windows/desk.cpp) puts the Room grid window in the middle
// column's top half, Match below it, and Network in the left column's bottom half; these are
// the middles of those windows' canvases.
constexpr double kRoomGrid[4] = {0.40, 0.15, 0.64, 0.45};
constexpr double kMatch[4] = {0.40, 0.70, 0.64, 0.85};
constexpr double kNetwork[4] = {0.04, 0.62, 0.32, 0.92};
// Inspecting a database, the Network window takes the left half; the places lie in its middle.
constexpr double kInspectedNetwork[4] = {0.04, 0.35, 0.41, 0.70};

const char* kTeachScript = R"(# two places in the NCARAI library, linked both ways, and a trip between them
open all
viewpoint library          # the library's room grid, swept at the start
teach library_south library  # the robot starts here
drive 5.2 8.6              # up the library
teach library_north library
link library_south library_north 0.6 both
navigate library_south     # over the network: recognize, plan, traverse, confirm
recognize                  # where it stands: library_south
select library_south
)";

// Runs the onboard program as a user would, its output (both streams) kept.
Run magellan_program(const test::TempDir& dir, const std::string& args) {
  const std::string out = dir.file("magellan.out");
  const int raw = std::system((std::string(MAGELLAN_PROGRAM) + " " + args + " > " + out + " 2>&1").c_str());
  std::ifstream in(out);
  std::ostringstream text;
  text << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

}  // namespace

TEST_CASE("a scripted session teaches two places, links them, navigates between them and screenshots the "
          "grids and the network",
          "[gui]") {
  const test::TempDir dir;
  const std::string db = dir.file("console.db"), script = dir.file("teach.txt"), png = dir.file("shot.png");
  write(script, kTeachScript);
  const Run r = console(dir, "--world ncarai --db " + db + " --script " + script + " --screenshot " + png +
                                 " --size 1280x800");
  INFO(r.output);
  REQUIRE(r.status == 0);

  {
    storage::Database file(db, storage::OpenMode::kReadOnly);
    storage::MapStore maps(file);
    CHECK(maps.place_names() == std::vector<std::string>{"library_north", "library_south"});
    CHECK(maps.room_names() == std::vector<std::string>{"library"});
    const auto north = maps.read_place("library_north"), south = maps.read_place("library_south");
    REQUIRE(north);
    REQUIRE(south);
    // 6.4 m apart in the world, as driven (the room's frame is turned from the world's).
    const hal::Vec2 apart = north->pose_in_room.translation() - south->pose_in_room.translation();
    CHECK(apart.norm() == Approx(6.4).margin(0.15));
    storage::NetworkStore net(file);
    // The link the robot did not drive keeps the operator's confidence; the one it drove has
    // learned from the trip, and link_events holds the change under the console's run.
    const auto up = net.read_link("library_south", "library_north"), down = net.read_link("library_north", "library_south");
    REQUIRE(up);
    REQUIRE(down);
    CHECK(up->confidence == Approx(0.6));
    CHECK(down->confidence > 0.6);
    CHECK(down->successes == 1);
    const auto history = net.history("library_north", "library_south");
    REQUIRE(history.size() == 1);
    CHECK(history[0].outcome == storage::LinkOutcome::kSuccess);
    CHECK(history[0].before == Approx(0.6));
    CHECK(history[0].run_id > 0);
  }

  const Image shot(png);
  REQUIRE(shot.width == 1280);
  REQUIRE(shot.height == 800);
  // An empty window is one or two colours with no spread; a grid is dozens of shades.
  for (const double* region : {kRoomGrid, kMatch, kNetwork}) {
    const auto [colours, spread] = shot.variety(region[0], region[1], region[2], region[3]);
    INFO("region " << region[0] << ", " << region[1] << ": " << colours << " colours, brightness spread " << spread);
    CHECK(colours >= 10);
    CHECK(spread > 15.0);
  }

  // The same file opened for inspection, with no world: the network is drawn, no robot runs.
  const std::string inspected = dir.file("inspect.png");
  const Run i = console(dir, "--db " + db + " --screenshot " + inspected + " --size 1280x800");
  INFO(i.output);
  REQUIRE(i.status == 0);
  const Image view(inspected);
  const auto [colours, spread] =
      view.variety(kInspectedNetwork[0], kInspectedNetwork[1], kInspectedNetwork[2], kInspectedNetwork[3]);
  CHECK(colours >= 10);
  CHECK(spread > 10.0);

  // What the console taught, `magellan navigate` uses from the same file: from the world's
  // start (at library_south) to library_north, over the link the operator gave. (It measures
  // the arrival against the world's place of that name, so the places above were taught
  // where the world file has them, under its names.)
  const Run n = magellan_program(dir, "navigate --world ncarai --db " + db + " --to library_north");
  INFO(n.output);
  CHECK(n.status == 0);
  CHECK_THAT(n.output, Catch::Contains("arrived at library_north"));
  storage::Database after(db, storage::OpenMode::kReadOnly);
  storage::NetworkStore net(after);
  CHECK(net.read_link("library_south", "library_north")->successes == 1);
  CHECK(net.history("library_south", "library_north").size() == 1);

  // Back in the console on that file: a navigation cancelled while the start is recognized,
  // another waited for with wait-arrival (the robot starts at library_south: no link to drive).
  write(script, R"(navigate library_north nowait
wait 30
cancel
navigate library_south nowait
wait-arrival
)");
  const Run c = console(dir, "--world ncarai --db " + db + " --script " + script + " --screenshot " + png +
                                 " --size 1280x800");
  INFO(c.output);
  CHECK(c.status == 0);
  CHECK(net.history("library_south", "library_north").size() == 1);  // nothing driven, nothing learned
}

TEST_CASE("deleting a place or a link through the console removes it from the database and the robot goes on",
          "[gui]") {
  const test::TempDir dir;
  const std::string db = dir.file("delete.db"), script = dir.file("delete.txt"), png = dir.file("shot.png");
  write(script, R"(viewpoint library
teach a library
drive 5.2 8.6
teach b library
link a b 0.7 both
delete link b a
delete place a
door library_office_door closed
people off
kidnap 5.2 5.0 90          # half way up the library, without telling the robot
recognize apply
)");
  const Run r = console(dir, "--world ncarai --db " + db + " --script " + script + " --screenshot " + png +
                                 " --size 1280x800");
  INFO(r.output);
  REQUIRE(r.status == 0);
  storage::Database file(db, storage::OpenMode::kReadOnly);
  CHECK(storage::MapStore(file).place_names() == std::vector<std::string>{"b"});
  CHECK(storage::NetworkStore(file).read_links().empty());  // a -> b went with a
  CHECK(Image(png).width == 1280);
}

TEST_CASE("a script that does not parse or fails names its line, and no screenshot is written", "[gui]") {
  const test::TempDir dir;
  const std::string db = dir.file("bad.db"), png = dir.file("shot.png");
  write(dir.file("typo.txt"), "open all\ntech north library\n");
  Run r = console(dir, "--world ncarai --db " + db + " --script " + dir.file("typo.txt") + " --screenshot " + png);
  CHECK(r.status != 0);
  CHECK_THAT(r.output, Catch::Contains("typo.txt:2: unknown action 'tech'"));
  write(dir.file("paused.txt"), "rate paused\nwait 10\n");
  r = console(dir, "--world ncarai --db " + db + " --script " + dir.file("paused.txt") + " --screenshot " + png);
  CHECK_THAT(r.output, Catch::Contains("paused.txt:2: 'wait' waits for the robot, which is paused"));
  // A link to a place nobody taught: refused by the controller, reported with the line.
  write(dir.file("unknown.txt"), "wait 2\nlink nowhere elsewhere\n");
  r = console(dir, "--world ncarai --db " + db + " --script " + dir.file("unknown.txt") + " --screenshot " + png);
  CHECK(r.status != 0);
  CHECK_THAT(r.output, Catch::Contains("unknown.txt:2:") && Catch::Contains("unknown place"));
  write(dir.file("arrival.txt"), "wait 2\nwait-arrival\n");  // no navigation under way
  r = console(dir, "--world ncarai --db " + db + " --script " + dir.file("arrival.txt") + " --screenshot " + png);
  CHECK(r.status != 0);
  CHECK_THAT(r.output, Catch::Contains("arrival.txt:2: no navigation to wait for"));
  write(dir.file("nowhere.txt"), "wait 2\nnavigate nowhere\n");
  r = console(dir, "--world ncarai --db " + db + " --script " + dir.file("nowhere.txt") + " --screenshot " + png);
  CHECK(r.status != 0);
  CHECK_THAT(r.output, Catch::Contains("nowhere.txt:2:") && Catch::Contains("unknown place"));
  write(dir.file("layout.txt"), "layout rearranged\n");  // NCARAI has no layouts
  r = console(dir, "--world ncarai --db " + db + " --script " + dir.file("layout.txt") + " --screenshot " + png);
  CHECK(r.status != 0);
  CHECK_THAT(r.output, Catch::Contains("layout.txt:1: layout failed"));
  CHECK_FALSE(std::ifstream(png).good());
}

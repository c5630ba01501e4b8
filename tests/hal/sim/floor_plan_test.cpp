#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "hal/io/config_error.hpp"
#include "hal/sim/floor_plan.hpp"

namespace magellan::hal::sim {
namespace {

namespace fs = std::filesystem;
using hal::io::ConfigError;
using hal::Segment;
using hal::Vec2;

// A scratch folder removed when the test ends.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("magellan_floor_plan_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const fs::path p = path / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
};

// A 10 x 8 map: a one-pixel wall ring around the room, a 2 x 2 block inside (image columns
// 3-4, rows 2-3 counted from the top) and a patch of unknown (205) that is not a wall.
constexpr int kW = 10, kH = 8;
std::vector<int> room_pixels() {
  std::vector<int> px(kW * kH, 254);
  for (int r = 0; r < kH; ++r)
    for (int c = 0; c < kW; ++c) {
      if (r == 0 || c == 0 || r == kH - 1 || c == kW - 1) px[r * kW + c] = 0;
      if ((c == 3 || c == 4) && (r == 2 || r == 3)) px[r * kW + c] = 0;
      if (c == 7 && r == 5) px[r * kW + c] = 205;
    }
  return px;
}
std::string p5(const std::vector<int>& px) {
  std::string s = "P5\n# written by the test\n" + std::to_string(kW) + " " + std::to_string(kH) + "\n255\n";
  for (int v : px) s.push_back(static_cast<char>(v));
  return s;
}
std::string p2(const std::vector<int>& px) {
  std::string s = "P2\n# ascii variant\n" + std::to_string(kW) + " " + std::to_string(kH) + "\n# max\n255\n";
  for (std::size_t i = 0; i < px.size(); ++i) s += std::to_string(px[i]) + ((i + 1) % kW ? " " : "\n");
  return s;
}

// Segments with endpoints ordered so two descriptions of one segment compare equal.
std::vector<std::array<double, 4>> canonical(const std::vector<Segment>& segs) {
  std::vector<std::array<double, 4>> out;
  for (const Segment& s : segs) {
    Vec2 a = s.a, b = s.b;
    if (b.x < a.x - 1e-9 || (std::abs(b.x - a.x) < 1e-9 && b.y < a.y)) std::swap(a, b);
    out.push_back({std::round(a.x * 1e6) / 1e6, std::round(a.y * 1e6) / 1e6,
                   std::round(b.x * 1e6) / 1e6, std::round(b.y * 1e6) / 1e6});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The expected boundary in cell units (x right, y up from the bottom row), mapped through
// resolution 0.5 and origin (-1, 2).
std::vector<Segment> expected_room_segments() {
  const auto m = [](double gx, double gy) { return Vec2{-1.0 + 0.5 * gx, 2.0 + 0.5 * gy}; };
  const double cells[][4] = {
      {0, 0, 10, 0}, {0, 8, 10, 8}, {0, 0, 0, 8}, {10, 0, 10, 8},  // ring, outside
      {1, 1, 9, 1},  {1, 7, 9, 7},  {1, 1, 1, 7}, {9, 1, 9, 7},    // ring, inside
      {3, 4, 5, 4},  {3, 6, 5, 6},  {3, 4, 3, 6}, {5, 4, 5, 6},    // the block
  };
  std::vector<Segment> out;
  for (const auto& c : cells) out.push_back({m(c[0], c[1]), m(c[2], c[3])});
  return out;
}

const char* kYaml =
    "image: room.pgm   # the map image\n"
    "resolution: 0.5\n"
    "origin: [-1.0, 2.0, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

TEST_CASE("a written PGM room becomes its boundary segments at map coordinates", "[unit]") {
  TempDir dir("room");
  dir.write("room.pgm", p5(room_pixels()));
  const std::string yaml = dir.write("room.yaml", kYaml);
  const FloorPlan fp = load_floor_plan(yaml);
  CHECK(fp.width == kW);
  CHECK(fp.height == kH);
  CHECK(fp.occupied_count == 2 * kW + 2 * (kH - 2) + 4);  // ring + block, not the unknown pixel
  CHECK(canonical(fp.segments) == canonical(expected_room_segments()));
}

TEST_CASE("ASCII PGM with comments gives the same map as binary", "[unit]") {
  TempDir dir("ascii");
  dir.write("room.pgm", p2(room_pixels()));
  const FloorPlan fp = load_floor_plan(dir.write("room.yaml", kYaml));
  CHECK(canonical(fp.segments) == canonical(expected_room_segments()));
}

TEST_CASE("16-bit PGM samples are scaled by maxval", "[unit]") {
  std::string s = "P5 " + std::to_string(kW) + " " + std::to_string(kH) + " 65535\n";
  for (int v : room_pixels()) {
    const int v16 = v * 257;  // 0 -> 0, 254 -> 65278, 205 -> 52685
    s.push_back(static_cast<char>(v16 >> 8));
    s.push_back(static_cast<char>(v16 & 0xff));
  }
  const PgmImage img = parse_pgm(s, "sixteen.pgm");
  CHECK(img.maxval == 65535);
  MapYaml y = parse_map_yaml(kYaml, "room.yaml");
  const auto occ = occupied_cells(img, y);
  CHECK(canonical(boundary_segments(occ, img.width, img.height, y)) ==
        canonical(expected_room_segments()));
}

TEST_CASE("negate swaps which pixels are walls and the origin yaw rotates the map", "[unit]") {
  // One black pixel in a 3 x 3 white image; negated, the eight white pixels are the walls.
  std::string s = "P5 3 3 255\n";
  for (int i = 0; i < 9; ++i) s.push_back(static_cast<char>(i == 4 ? 0 : 255));
  const PgmImage img = parse_pgm(s, "dot.pgm");
  MapYaml y = parse_map_yaml("image: dot.pgm\nresolution: 1.0\norigin: [0, 0, 0]\n", "dot.yaml");
  const auto plain = occupied_cells(img, y);
  CHECK(std::count(plain.begin(), plain.end(), 1) == 1);
  y.negate = true;
  const auto negated = occupied_cells(img, y);
  CHECK(std::count(negated.begin(), negated.end(), 1) == 8);
  // The ring's 8 boundary runs: the 4 outer sides and the 4 sides of the hole.
  CHECK(boundary_segments(negated, 3, 3, y).size() == 8);

  y.negate = false;
  y.origin = {1.0, 1.0, hal::kPi / 2};  // map x axis points along world y
  const auto segs = boundary_segments(occupied_cells(img, y), 3, 3, y);
  REQUIRE(segs.size() == 4);
  // Cell (1, 1) spans map [1, 2] x [1, 2]; rotated by 90 degrees about (1, 1): x in [-1, 0],
  // y in [2, 3].
  for (const Segment& seg : segs)
    for (const Vec2 p : {seg.a, seg.b}) {
      CHECK((p.x == Approx(-1.0).margin(1e-9) || p.x == Approx(0.0).margin(1e-9)));
      CHECK((p.y == Approx(2.0).margin(1e-9) || p.y == Approx(3.0).margin(1e-9)));
    }
}

TEST_CASE("malformed PGM files are errors naming the file and the fault", "[unit]") {
  TempDir dir("bad");
  dir.write("room.yaml", kYaml);
  const std::string good = p5(room_pixels());
  const struct {
    const char* what;
    std::string bytes;
    const char* message;
  } cases[] = {
      {"bad magic", "P6\n10 8\n255\n" + good.substr(good.size() - kW * kH), "magic"},
      {"not an image at all", "hello", "magic"},
      {"truncated data", good.substr(0, good.size() - 5), "truncated"},
      {"missing height", "P5\n10\n", "height"},
      {"letters in the header", "P5\n10 eight\n255\n", "height"},
      {"zero width", "P5\n0 8\n255\n", "size"},
      {"maxval out of range", "P5\n10 8\n70000\n", "maximum grey value"},
      {"ASCII value above maxval", "P2\n2 1\n100\n50 101\n", "exceeds"},
      {"ASCII data truncated", "P2\n2 2\n255\n0 0 0\n", "truncated"},
  };
  for (const auto& c : cases) {
    SECTION(c.what) {
      const std::string pgm = dir.write("room.pgm", c.bytes);
      try {
        load_floor_plan((dir.path / "room.yaml").string());
        FAIL("no error for " << c.what);
      } catch (const ConfigError& e) {
        CHECK(e.file() == pgm);
        CHECK_THAT(e.what(), Catch::Contains(pgm) && Catch::Contains(c.message));
      }
    }
  }
}

TEST_CASE("map YAML faults name the YAML file and line", "[unit]") {
  const auto line_of_error = [](const std::string& text) {
    try {
      parse_map_yaml(text, "map.yaml");
    } catch (const ConfigError& e) {
      CHECK(e.file() == "map.yaml");
      return e.line();
    }
    FAIL("no error");
    return -1;
  };
  CHECK(line_of_error("image: a.pgm\nresolution: 0.05\norigin: [0, 0]\n") == 3);
  CHECK(line_of_error("image: a.pgm\nresolution: fine\norigin: [0, 0, 0]\n") == 2);
  CHECK(line_of_error("image: a.pgm\n\n# c\nresolutoin: 0.1\n") == 4);
  CHECK(line_of_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 2\n") == 4);
  CHECK(line_of_error("image: a.pgm\nimage: b.pgm\n") == 2);
  CHECK(line_of_error("image: a.pgm\norigin: [0, 0, 0]\n") == 0);  // missing resolution
  const MapYaml y = parse_map_yaml("image: \"my map.pgm\"\nresolution: 0.1\norigin: [1.5, -2, 0.5]\n"
                                   "mode: trinary\n", "map.yaml");
  CHECK(y.image == "my map.pgm");
  CHECK(y.origin.x == 1.5);
  CHECK(y.origin.y == -2.0);
  CHECK(y.origin.theta == Approx(0.5));
  CHECK(y.occupied_thresh == 0.65);  // map_server's usual value when absent

  TempDir dir("missing");
  const std::string yaml = dir.write("m.yaml", "image: nowhere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  CHECK_THROWS_WITH(load_floor_plan(yaml), Catch::Contains(yaml + ":1:") && Catch::Contains("nowhere.pgm"));
  CHECK_THROWS_WITH(load_floor_plan((dir.path / "absent.yaml").string()), Catch::Contains("absent.yaml"));
}

// Reference maps in ../shared/data are optional: an outside checkout has none.
bool shared_map(const std::string& name, std::string& path) {
  path = std::string(MAGELLAN_SHARED_DATA_DIR) + "/maps/" + name;
  if (fs::exists(path)) return true;
  WARN("skipped: reference map " << path << " is not present");
  return false;
}

TEST_CASE("the lse_arena map_server map loads into a plausible set of walls", "[integration]") {
  std::string path;
  if (!shared_map("lse_arena.yaml", path)) return;
  const FloorPlan fp = load_floor_plan(path);
  CHECK(fp.width == 80);
  CHECK(fp.height == 60);
  CHECK(fp.yaml.resolution_m == Approx(0.05));
  REQUIRE(fp.occupied_count > 0);
  // Merged runs: far fewer segments than boundary pixel edges, and all inside the 4 x 3 m map.
  CHECK(fp.segments.size() >= 4);
  CHECK(fp.segments.size() < fp.occupied_count);
  double length = 0.0;
  for (const Segment& s : fp.segments) {
    CHECK((s.a.x == s.b.x || s.a.y == s.b.y));
    for (const Vec2 p : {s.a, s.b}) {
      CHECK(p.x >= -1e-9);
      CHECK(p.x <= 4.0 + 1e-9);
      CHECK(p.y >= -1e-9);
      CHECK(p.y <= 3.0 + 1e-9);
    }
    length += s.length();
  }
  // Every occupied pixel has at most four 5 cm edges on the boundary.
  CHECK(length <= 4 * 0.05 * static_cast<double>(fp.occupied_count) + 1e-6);
  CHECK(length >= 2 * (4.0 + 3.0) - 1e-6);  // at least the arena's own perimeter
}

TEST_CASE("the Willow Garage floor plan gives thousands of segments, not millions", "[integration]") {
  std::string path;
  if (!shared_map("willow-full.yaml", path)) return;
  const FloorPlan fp = load_floor_plan(path);
  CHECK(fp.width == 584);
  CHECK(fp.height == 526);
  CHECK(fp.segments.size() > 500);
  CHECK(fp.segments.size() < 20000);
  for (const Segment& s : fp.segments) {
    CHECK(s.a.x >= -1e-9);
    CHECK(s.b.x <= 58.4 + 1e-9);
  }
}

}  // namespace
}  // namespace magellan::hal::sim

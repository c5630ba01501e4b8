#include <catch2/catch.hpp>

#include "hal/io/config_error.hpp"
#include "storage/database.hpp"
#include "storage/map_files.hpp"
#include "storage/map_store.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

int state(std::int16_t c) { return c > 0 ? 1 : (c < 0 ? -1 : 0); }

std::uint8_t pixel(const std::string& pgm, int width, int height, int column, int row) {
  const std::size_t header = pgm.size() - static_cast<std::size_t>(width) * height;
  return static_cast<std::uint8_t>(pgm[header + static_cast<std::size_t>(row) * width + column]);
}

TEST_CASE("two grids compare cell by cell by state, and only at the same geometry", "[unit]") {
  GridRecord a = test::sample_grid("room", 4, 2, 3);
  a.cells = {5, -5, 0, 7, -1, 0, 3, -2};
  GridRecord b = a;
  b.cells = {9, 4, 0, 0, -8, 6, -3, -2};
  const GridComparison c = compare_grids(a, b);
  CHECK(c.both == 5);           // cells 0, 1, 4, 6, 7
  CHECK(c.agree == 3);          // 0 (occupied), 4 and 7 (free)
  CHECK(c.occupied_free == 1);  // 6
  CHECK(c.free_occupied == 1);  // 1
  CHECK(c.only_a == 1);         // 3
  CHECK(c.only_b == 1);         // 5
  const GridComparison same = compare_grids(a, a);
  CHECK(same.agree == same.both);
  CHECK(same.both == 6);
  GridRecord moved = a;
  moved.origin.x += 0.1;
  CHECK_THROWS_AS(compare_grids(a, moved), std::invalid_argument);
  GridRecord wider = test::sample_grid("room", 8, 2, 3);
  CHECK_THROWS_AS(compare_grids(a, wider), std::invalid_argument);
}

TEST_CASE("a map file round trip keeps every cell's three-state class", "[unit]") {
  test::TempDir dir;
  const GridRecord grid = test::sample_grid("room", 96, 64, 17);  // not square: rows vs columns
  const std::string yaml = dir.file("lab.yaml");
  const std::string image = export_map_files(grid, yaml, "room 'lab'");
  CHECK(image == dir.file("lab.pgm"));
  const GridRecord back = import_map_files(yaml);
  REQUIRE(back.width == grid.width);
  REQUIRE(back.height == grid.height);
  CHECK(back.resolution_m == grid.resolution_m);
  CHECK(back.origin.x == Approx(grid.origin.x).margin(1e-12));
  CHECK(back.origin.y == Approx(grid.origin.y).margin(1e-12));
  CHECK(back.origin.theta == Approx(grid.origin.theta).margin(1e-12));
  int mismatches = 0, occupied = 0, free = 0, unknown = 0;
  for (std::size_t i = 0; i < grid.cells.size(); ++i) {
    mismatches += state(grid.cells[i]) != state(back.cells[i]);
    occupied += back.cells[i] > 0;
    free += back.cells[i] < 0;
    unknown += back.cells[i] == 0;
  }
  CHECK(mismatches == 0);
  CHECK(occupied > 500);  // all three states were exercised
  CHECK(free > 500);
  CHECK(unknown > 500);
  // Exporting the import again writes the same image byte for byte.
  CHECK(map_pgm_bytes(back) == test::read_bytes(image));
}

TEST_CASE("map export follows the map_server conventions", "[unit]") {
  GridRecord g;
  g.kind = "room";
  g.width = 4;
  g.height = 3;
  g.resolution_m = 0.5;
  g.origin = {10.0, 20.0, 0.0};  // centre of the grid in the room frame
  g.cells.assign(12, 0);
  g.cells[2 * 4 + 0] = 40;   // (cx 0, cy 2): top-left of the image
  g.cells[0 * 4 + 3] = -40;  // (cx 3, cy 0): bottom-right
  const std::string pgm = map_pgm_bytes(g);
  CHECK(pgm.rfind("P5\n4 3\n255\n", 0) == 0);
  CHECK(pgm.size() == 11 + 12);
  CHECK(pixel(pgm, 4, 3, 0, 0) == kPgmOccupied);
  CHECK(pixel(pgm, 4, 3, 3, 2) == kPgmFree);
  CHECK(pixel(pgm, 4, 3, 1, 1) == kPgmUnknown);
  CHECK(kPgmOccupied == 0);
  CHECK(kPgmFree == 254);
  CHECK(kPgmUnknown == 205);
  // The origin is the lower-left corner: the centre minus half the extent.
  CHECK(map_yaml_text(g, "lab.pgm") ==
        "image: lab.pgm\nmode: trinary\nresolution: 0.5\norigin: [9, 19.25, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  // A rotated grid: the corner is rotated about the centre.
  g.origin = {0.0, 0.0, hal::kPi / 2};
  const std::string rotated = map_yaml_text(g, "r.pgm");
  const std::size_t at = rotated.find("origin: [");
  REQUIRE(at != std::string::npos);
  std::size_t used = 0;
  const double x = std::stod(rotated.substr(at + 9), &used);
  const double y = std::stod(rotated.substr(at + 9 + used + 1));
  CHECK(x == Approx(0.75));
  CHECK(y == Approx(-1.0));
}

TEST_CASE("map import reads another tool's map by its thresholds", "[unit]") {
  // A map_server trinary map with grey levels besides the three canonical ones.
  const std::string yaml =
      "image: other.pgm\nresolution: 0.05\norigin: [-1.0, -0.5, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::string pgm = "P5\n# written elsewhere\n3 2\n255\n";
  for (const int v : {0, 80, 205, 254, 230, 128}) pgm.push_back(static_cast<char>(v));
  MapImportOptions opt;
  opt.occupied_cell = 250;
  opt.free_cell = -120;
  const GridRecord g = grid_from_map_text(yaml, "other.yaml", pgm, "other.pgm", opt);
  CHECK(g.kind == "room");
  CHECK(g.width == 3);
  CHECK(g.height == 2);
  CHECK(g.origin.x == Approx(-1.0 + 0.075));
  CHECK(g.origin.y == Approx(-0.5 + 0.05));
  // Image row 0 is the top (cy 1). p = (255 - v) / 255: 0 -> 1.0 occupied, 80 -> 0.69 occupied,
  // 205 -> 0.196 unknown, 254 -> 0.004 free, 230 -> 0.098 free, 128 -> 0.498 unknown.
  CHECK(g.cells == std::vector<std::int16_t>{-120, -120, 0, 250, 250, 0});

  CHECK_THROWS_AS(grid_from_map_text("resolution: 0.05\n", "x.yaml", pgm, "x.pgm"), hal::io::ConfigError);
  CHECK_THROWS_WITH(grid_from_map_text(yaml, "other.yaml", "P5\n3 2\n255\nab", "other.pgm"),
                    Catch::Contains("other.pgm") && Catch::Contains("truncated"));
  test::TempDir dir;
  CHECK_THROWS_WITH(import_map_files(dir.file("none.yaml")),
                    Catch::Contains("none.yaml") && Catch::Contains("cannot open"));
}

TEST_CASE("a room grid goes through the database and the map files unchanged in class", "[unit]") {
  test::TempDir dir;
  const std::string db_path = dir.file("m.db");
  const GridRecord grid = test::sample_grid("room", 128, 128, 5);
  {
    Database db(db_path, OpenMode::kReadWrite);
    MapStore(db).write_room({"lab", "", grid});
  }
  GridRecord exported;
  {
    Database db(db_path, OpenMode::kReadOnly);
    exported = MapStore(db).read_room("lab")->grid;
  }
  export_map_files(exported, dir.file("lab.yaml"));
  {
    Database db(db_path, OpenMode::kReadWrite);
    MapStore(db).write_room({"copy", "", import_map_files(dir.file("lab.yaml"))});
  }
  Database db(db_path, OpenMode::kReadOnly);
  const GridRecord copy = MapStore(db).read_room("copy")->grid;
  REQUIRE(copy.cells.size() == grid.cells.size());
  for (std::size_t i = 0; i < grid.cells.size(); ++i)
    REQUIRE(state(copy.cells[i]) == state(grid.cells[i]));
}

}  // namespace
}  // namespace magellan::storage

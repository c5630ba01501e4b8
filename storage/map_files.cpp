#include "storage/map_files.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "hal/io/input_file.hpp"
#include "hal/io/map_server.hpp"
#include "storage/grid_table.hpp"
#include "storage/storage_error.hpp"

namespace magellan::storage {

namespace {

// Shortest text that reads back as the same double.
std::string number(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

void check_grid(const GridRecord& grid) {
  if (const std::string p = grid_record_problem(grid); !p.empty())
    throw std::invalid_argument("cannot export the grid: " + p);
}

std::string image_beside(const std::string& yaml_path, const hal::io::MapYaml& yaml) {
  const std::filesystem::path image(yaml.image);
  return image.is_absolute() ? image.string()
                             : (std::filesystem::path(yaml_path).parent_path() / image).string();
}

void write_whole(const std::string& path, const std::string& bytes) {
  // stdio keeps errno, so the message can say why (a full disk shows at the close).
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw StorageError(path, std::string("cannot open for writing: ") + std::strerror(errno));
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed)
    throw StorageError(path, std::string("write failed: ") + std::strerror(wrote ? errno : write_errno));
}

}  // namespace

std::string map_yaml_text(const GridRecord& grid, const std::string& image_name,
                          const std::string& comment) {
  check_grid(grid);
  const double half_w = 0.5 * grid.width * grid.resolution_m;
  const double half_h = 0.5 * grid.height * grid.resolution_m;
  const hal::Vec2 corner = grid.origin.apply({-half_w, -half_h});
  std::string y;
  if (!comment.empty()) y += "# " + comment + "\n";
  y += "image: " + image_name + "\n";
  y += "mode: trinary\n";
  y += "resolution: " + number(grid.resolution_m) + "\n";
  y += "origin: [" + number(corner.x) + ", " + number(corner.y) + ", " +
       number(grid.origin.theta) + "]\n";
  y += "negate: 0\n";
  y += "occupied_thresh: 0.65\n";
  y += "free_thresh: 0.196\n";
  return y;
}

std::string map_pgm_bytes(const GridRecord& grid) {
  check_grid(grid);
  std::string out = "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) +
                    "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height));
  for (int row = 0; row < grid.height; ++row) {
    const int cy = grid.height - 1 - row;  // row 0 is the top: the highest y
    for (int cx = 0; cx < grid.width; ++cx) {
      const std::int16_t c = grid.cells[static_cast<std::size_t>(cy) * grid.width + cx];
      const std::uint8_t px = c > 0 ? kPgmOccupied : (c < 0 ? kPgmFree : kPgmUnknown);
      out[header + static_cast<std::size_t>(row) * grid.width + cx] = static_cast<char>(px);
    }
  }
  return out;
}

std::string export_image_path(const std::string& yaml_path) {
  std::filesystem::path image(yaml_path);
  image.replace_extension(".pgm");
  return image.string();
}

std::string map_image_path(const std::string& yaml_path) {
  const std::string text = hal::io::read_input_file(yaml_path, hal::io::kMaxMapYamlBytes, "map YAML file");
  return image_beside(yaml_path, hal::io::parse_map_yaml(text, yaml_path));
}

std::string export_map_files(const GridRecord& grid, const std::string& yaml_path,
                             const std::string& comment) {
  const std::filesystem::path image(export_image_path(yaml_path));
  if (image == std::filesystem::path(yaml_path))
    throw StorageError(yaml_path, "the map YAML file must not end in .pgm");
  const std::string pgm = map_pgm_bytes(grid);
  const std::string yaml = map_yaml_text(grid, image.filename().string(), comment);
  write_whole(image.string(), pgm);
  write_whole(yaml_path, yaml);
  return image.string();
}

GridRecord grid_from_map_text(const std::string& yaml_text, const std::string& yaml_source,
                              const std::string& pgm_bytes, const std::string& image_source,
                              const MapImportOptions& options) {
  if (options.occupied_cell <= 0 || options.free_cell >= 0)
    throw std::invalid_argument("map import needs occupied_cell > 0 and free_cell < 0");
  const hal::io::MapYaml yaml = hal::io::parse_map_yaml(yaml_text, yaml_source);
  const hal::io::PgmImage image = hal::io::parse_pgm(pgm_bytes, image_source);
  if (image.width > kMaxGridSide || image.height > kMaxGridSide)
    throw StorageError(image_source, "image of " + std::to_string(image.width) + " x " +
                                         std::to_string(image.height) +
                                         " pixels is larger than a grid can be (" +
                                         std::to_string(kMaxGridSide) + " per side)");
  GridRecord g;
  g.kind = options.kind;
  g.width = image.width;
  g.height = image.height;
  g.resolution_m = yaml.resolution_m;
  g.prior = options.prior;
  const hal::Vec2 centre =
      yaml.origin.apply({0.5 * g.width * g.resolution_m, 0.5 * g.height * g.resolution_m});
  g.origin = {centre.x, centre.y, yaml.origin.theta};
  g.cells.assign(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), 0);
  const double maxval = image.maxval;
  for (int row = 0; row < g.height; ++row) {
    const int cy = g.height - 1 - row;
    for (int cx = 0; cx < g.width; ++cx) {
      const double v = image.at(cx, row);
      // map_server's trinary reading of a pixel.
      const double p = yaml.negate ? v / maxval : (maxval - v) / maxval;
      std::int16_t cell = 0;
      if (p > yaml.occupied_thresh)
        cell = options.occupied_cell;
      else if (p < yaml.free_thresh)
        cell = options.free_cell;
      g.cells[static_cast<std::size_t>(cy) * g.width + cx] = cell;
    }
  }
  return g;
}

GridRecord import_map_files(const std::string& yaml_path, const MapImportOptions& options) {
  const std::string yaml_text = hal::io::read_input_file(yaml_path, hal::io::kMaxMapYamlBytes, "map YAML file");
  const std::string image_path = image_beside(yaml_path, hal::io::parse_map_yaml(yaml_text, yaml_path));
  const std::string pgm = hal::io::read_input_file(image_path, hal::io::kMaxPgmBytes, "map image");
  return grid_from_map_text(yaml_text, yaml_path, pgm, image_path, options);
}

GridComparison compare_grids(const GridRecord& a, const GridRecord& b) {
  if (a.width != b.width || a.height != b.height || a.resolution_m != b.resolution_m ||
      a.origin != b.origin || a.cells.size() != b.cells.size())
    throw std::invalid_argument("the grids differ in size, resolution or centre (" + std::to_string(a.width) +
                       " x " + std::to_string(a.height) + " against " + std::to_string(b.width) +
                       " x " + std::to_string(b.height) + ")");
  GridComparison c;
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    const int x = (a.cells[i] > 0) - (a.cells[i] < 0), y = (b.cells[i] > 0) - (b.cells[i] < 0);
    if (x != 0 && y != 0) {
      ++c.both;
      c.agree += x == y;
      c.occupied_free += x > 0 && y < 0;
      c.free_occupied += x < 0 && y > 0;
    } else {
      c.only_a += x != 0 && y == 0;
      c.only_b += x == 0 && y != 0;
    }
  }
  return c;
}

}  // namespace magellan::storage

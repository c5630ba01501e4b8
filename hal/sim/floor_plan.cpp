#include "hal/sim/floor_plan.hpp"

#include <filesystem>

#include "hal/io/config_error.hpp"
#include "hal/io/input_file.hpp"

namespace magellan::hal::sim {

using hal::io::ConfigError;

std::vector<hal::Segment> boundary_segments(const std::vector<std::uint8_t>& occupied, int width,
                                            int height, const MapYaml& yaml) {
  // Cell (c, j) counts j from the bottom row: the origin is the lower-left pixel's corner.
  const auto occ = [&](int c, int j) -> bool {
    if (c < 0 || j < 0 || c >= width || j >= height) return false;
    return occupied[static_cast<std::size_t>(height - 1 - j) * static_cast<std::size_t>(width) +
                    static_cast<std::size_t>(c)] != 0;
  };
  const double res = yaml.resolution_m;
  const auto to_map = [&](int gx, int gy) { return yaml.origin.apply({gx * res, gy * res}); };
  std::vector<hal::Segment> out;
  // Horizontal grid lines y = k: an edge at column c where the cells below and above differ.
  for (int k = 0; k <= height; ++k) {
    int run_start = -1;
    for (int c = 0; c <= width; ++c) {
      const bool edge = c < width && occ(c, k - 1) != occ(c, k);
      if (edge && run_start < 0) run_start = c;
      if (!edge && run_start >= 0) {
        out.push_back({to_map(run_start, k), to_map(c, k)});
        run_start = -1;
      }
    }
  }
  // Vertical grid lines x = k: an edge at row j where the cells left and right differ.
  for (int k = 0; k <= width; ++k) {
    int run_start = -1;
    for (int j = 0; j <= height; ++j) {
      const bool edge = j < height && occ(k - 1, j) != occ(k, j);
      if (edge && run_start < 0) run_start = j;
      if (!edge && run_start >= 0) {
        out.push_back({to_map(k, run_start), to_map(k, j)});
        run_start = -1;
      }
    }
  }
  return out;
}

FloorPlan load_floor_plan(const std::string& yaml_path) {
  FloorPlan fp;
  fp.yaml_path = yaml_path;
  const std::string text = hal::io::read_input_file(yaml_path, hal::io::kMaxMapYamlBytes, "floor plan YAML file");
  fp.yaml = parse_map_yaml(text, yaml_path);
  const std::filesystem::path image(fp.yaml.image);
  fp.image_path = image.is_absolute()
      ? image.string()
      : (std::filesystem::path(yaml_path).parent_path() / image).string();
  std::string bytes;
  try {
    bytes = hal::io::read_input_file(fp.image_path, hal::io::kMaxPgmBytes, "floor plan image");
  } catch (const hal::io::InputFileError& e) {
    // The YAML's image line is where the fix goes.
    throw ConfigError(yaml_path, fp.yaml.image_line, "the floor plan image '" + fp.image_path + "': " + e.message());
  }
  const PgmImage img = parse_pgm(bytes, fp.image_path);
  fp.width = img.width;
  fp.height = img.height;
  const std::vector<std::uint8_t> occ = occupied_cells(img, fp.yaml);
  for (auto o : occ) fp.occupied_count += o;
  fp.segments = boundary_segments(occ, img.width, img.height, fp.yaml);
  return fp;
}

}  // namespace magellan::hal::sim

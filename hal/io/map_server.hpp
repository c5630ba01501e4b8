// ROS map_server occupancy maps (a PGM image and the YAML that places it): the reader the
// simulator's floor plans and the storage's map import share. Free 254, occupied 0, unknown
// 205 as map_saver writes them; any PGM that map_server reads is accepted.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hal/geometry.hpp"

namespace magellan::hal::io {

// The keys of a map_server YAML file that a floor plan uses.
struct MapYaml {
  std::string image;              // PGM path as written (relative to the YAML's folder)
  int image_line = 0;             // line of the image key, for messages
  double resolution_m = 0.0;      // edge of one pixel, m
  hal::Pose2 origin;              // pose of the lower-left pixel's outer corner, map frame
  bool negate = false;            // true: white is occupied
  double occupied_thresh = 0.65;  // occupancy above this is a wall
  double free_thresh = 0.196;     // occupancy below this is free (kept for completeness)
};

// Reads the few map_server keys (image, resolution, origin, negate, occupied_thresh,
// free_thresh, mode) from a line-oriented YAML subset. Throws hal::io::ConfigError (file:line).
MapYaml parse_map_yaml(std::string_view text, const std::string& source);

// A greyscale image; row 0 is the top row, as in the file.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 0;                      // 1..65535; samples are 0..maxval
  std::vector<std::uint16_t> pixels;   // row-major, width * height samples

  std::uint16_t at(int column, int row) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(column)];
  }
};

// Parses binary (P5) or ASCII (P2) PGM, with comments, 8- or 16-bit samples. Throws
// hal::io::ConfigError naming the file and the fault (bad magic, bad header, truncated data).
PgmImage parse_pgm(std::string_view bytes, const std::string& source);

// Occupied cells per the map_server convention: p = (maxval - v) / maxval (v / maxval when
// negated), occupied when p > occupied_thresh. Row-major like the image (row 0 on top).
std::vector<std::uint8_t> occupied_cells(const PgmImage& image, const MapYaml& yaml);

}  // namespace magellan::hal::io

// ROS map_server floor plans (a PGM occupancy image and the YAML that places it) turned into
// wall segments for the simulator (docs/worlds.md). Only the occupied/not-occupied
// distinction matters here: occupied pixels become solid, everything else is open floor.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hal/geometry.hpp"
#include "hal/io/map_server.hpp"

namespace magellan::hal::sim {

using hal::io::MapYaml;
using hal::io::occupied_cells;
using hal::io::parse_map_yaml;
using hal::io::parse_pgm;
using hal::io::PgmImage;

// The boundary between occupied and non-occupied cells (outside the image counts as not
// occupied) as maximal straight axis-aligned runs, in the map frame (yaml.origin applied).
std::vector<hal::Segment> boundary_segments(const std::vector<std::uint8_t>& occupied, int width,
                                            int height, const MapYaml& yaml);

struct FloorPlan {
  std::string yaml_path;
  std::string image_path;         // resolved against the YAML's folder
  MapYaml yaml;
  int width = 0;                  // pixels
  int height = 0;
  std::size_t occupied_count = 0; // occupied pixels
  std::vector<hal::Segment> segments;  // map frame, m
};

// Loads a YAML file and its image. Errors name the file (and line) at fault.
FloorPlan load_floor_plan(const std::string& yaml_path);

}  // namespace magellan::hal::sim

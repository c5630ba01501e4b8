// ROS map_server map files (a P5 PGM image and the YAML that places it) from and to a stored
// grid, so maps can be viewed and edited with ordinary tools. Only the three states matching
// uses survive the trip (docs/recognition.md): occupied (> 0), free (< 0), unknown (== 0);
// log-odds magnitudes do not.
//
// Conventions (map_server): pixel 0 = occupied, 254 = free, 205 = unknown, negate 0,
// occupied_thresh 0.65, free_thresh 0.196; `origin` is the pose of the lower-left pixel's
// outer corner in the room frame; image row 0 is the top row (the highest y).
#pragma once

#include <cstdint>
#include <string>

#include "storage/records.hpp"

namespace magellan::storage {

inline constexpr std::uint8_t kPgmOccupied = 0;
inline constexpr std::uint8_t kPgmFree = 254;
inline constexpr std::uint8_t kPgmUnknown = 205;

struct MapImportOptions {
  std::string kind = "room";       // kind of the grid made from the image
  std::int16_t occupied_cell = 100;  // log-odds fixed point written for occupied pixels (> 0)
  std::int16_t free_cell = -100;     // log-odds fixed point written for free pixels (< 0)
  double prior = 0.5;              // prior of the grid made from the image
};

// The YAML text for a grid whose image file is named image_name (relative to the YAML's
// folder); comment, when given, goes on a '#' line at the top.
std::string map_yaml_text(const GridRecord& grid, const std::string& image_name,
                          const std::string& comment = "");
// The binary (P5) PGM image of a grid.
std::string map_pgm_bytes(const GridRecord& grid);

// Writes yaml_path and, beside it with the same stem, the .pgm image. Returns the image path.
// Throws StorageError naming the file that cannot be written.
std::string export_map_files(const GridRecord& grid, const std::string& yaml_path,
                             const std::string& comment = "");

// The image export_map_files writes beside yaml_path (the same stem, .pgm).
std::string export_image_path(const std::string& yaml_path);
// The image a map YAML names, resolved against the YAML's folder (reads and parses the YAML).
std::string map_image_path(const std::string& yaml_path);

// Reads a YAML + PGM pair as a grid. Throws hal::io::ConfigError (file:line) for a malformed
// pair and StorageError for one that cannot be read.
GridRecord import_map_files(const std::string& yaml_path, const MapImportOptions& options = {});

// The same from text already read: yaml_source and image_source name them in messages.
GridRecord grid_from_map_text(const std::string& yaml_text, const std::string& yaml_source,
                              const std::string& pgm_bytes, const std::string& image_source,
                              const MapImportOptions& options = {});

// Cell states of two grids of the same geometry compared (state = sign of the log-odds).
struct GridComparison {
  long both = 0;           // cells known in both
  long agree = 0;          // ... in the same state
  long occupied_free = 0;  // occupied in a, free in b
  long free_occupied = 0;  // free in a, occupied in b
  long only_a = 0, only_b = 0;  // known in one grid only
};

// Throws std::invalid_argument when the grids differ in size, resolution or centre.
GridComparison compare_grids(const GridRecord& a, const GridRecord& b);

}  // namespace magellan::storage

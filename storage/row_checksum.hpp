// Checksums of the map's rows (schema version 2): FNV-1a 64 over every field but the row id
// -- names, references, poses bit for bit -- stored beside the fields, so `magellan db check`
// finds a pose or transform changed by one byte, which no range check can (a heading of
// 0.7854 damaged to 0.7856 is still a heading). A grid's row checksum covers what nothing
// else verifies -- kind, resolution, origin, prior; its size, encoding and blob checksum are
// checked against the blob itself, so each damage is reported once.
#pragma once

#include <cstdint>
#include <string>

#include "hal/geometry.hpp"

namespace SQLite {
class Database;
}

namespace magellan::storage {

std::int64_t room_row_checksum(const std::string& name, const std::string& frame, std::int64_t grid_id);
std::int64_t place_row_checksum(const std::string& name, std::int64_t room_id, const hal::Pose2& pose,
                                std::int64_t grid_id);
std::int64_t transform_row_checksum(std::int64_t from_room, std::int64_t to_room, const hal::Pose2& pose);

std::int64_t grid_row_checksum(const std::string& kind, double resolution_m, const hal::Pose2& origin,
                               double prior);

// Sets row_checksum on every grids, rooms, places and room_transforms row (the schema
// version 2 migration, for rows written before it).
void fill_row_checksums(SQLite::Database& db);

}  // namespace magellan::storage

// Rows of the grids table: validating a GridRecord, writing it as a checksummed blob, reading
// it back with the checksum verified. Shared by the map store and the checker.
#pragma once

#include <cstdint>
#include <string>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace magellan::storage {

// Empty when the record can be stored; otherwise what is wrong with it.
std::string grid_record_problem(const GridRecord& grid);

// Inserts the grid and returns its row id. Throws StorageError naming owner (e.g. "place
// 'lab'") when the record is invalid.
std::int64_t insert_grid(Database& db, const GridRecord& grid, const std::string& owner);

// Reads grid `id`. Throws StorageError naming the grid id and owner when the row is missing,
// its checksum does not match its blob, or the blob does not decode.
GridRecord read_grid(Database& db, std::int64_t id, const std::string& owner);

// The fault of a stored grid's blob, empty when it is sound: checks the checksum column
// against the blob, then the blob's header against the row, then decodes it.
std::string grid_blob_problem(const std::string& encoding, std::int64_t version, int width,
                              int height, const std::uint8_t* data, std::size_t size,
                              std::int64_t stored_checksum);

}  // namespace magellan::storage

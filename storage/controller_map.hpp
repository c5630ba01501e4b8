// Conversion between the controller's taught map (map::WorldMap: grids, places, room
// transforms, links) and the storage records, so the host can persist what teaching produced
// and load it back into a new controller before its first tick.
#pragma once

#include <string>

#include "controller/map/world_map.hpp"
#include "storage/map_store.hpp"
#include "storage/records.hpp"
#include "storage/similarity_store.hpp"

namespace magellan::storage {

GridRecord to_record(const controller::grid::EvidenceGrid& grid, const char* kind,
                     const hal::Pose2& origin);
// Copies a stored grid's cells into grid; throws StorageError-free std::invalid_argument when
// the sizes or resolution differ from the controller's grids.
void load_grid(const GridRecord& record, controller::grid::EvidenceGrid& grid, const std::string& what);

// Empty when the controller can use record as a grid of the geometry options gives: the same
// cells and resolution, the same prior, cells within the clamping bounds, and, for a room grid
// (centred), centred on its room's frame as the controller's room grids are. Otherwise what
// does not fit, in words ("40 x 30 cells at 1000 m; the controller uses 128 x 128 at 0.119 m").
std::string controller_grid_problem(const GridRecord& record, const controller::grid::EvidenceGridOptions& options,
                                    bool centred);

MapRecord to_record(const controller::map::WorldMap& map);
std::vector<LinkRecord> links_of(const controller::map::WorldMap& map);

// A place's comparisons with the other places, as stored.
PlaceSimilarity similarity_of(const controller::map::WorldMap& map, controller::map::PlaceId place);
// Writes stored comparisons into a map whose places are loaded; throws std::invalid_argument
// naming a place the map lacks.
void load_similarity(const std::vector<PlaceSimilarity>& stored, controller::map::WorldMap& map);

// Loads rooms, places, transforms and links into an empty map. Throws std::invalid_argument
// naming what does not fit (capacity, grid geometry, unknown names).
void load_map(const MapRecord& record, const std::vector<LinkRecord>& links,
              controller::map::WorldMap& map);

}  // namespace magellan::storage

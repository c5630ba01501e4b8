// The host's side of storage (DESIGN.md section 11): the controller never touches SQLite; the
// host writes what teaching produced and loads a taught map into a new controller before
// its first tick.
#pragma once

#include <cstdint>
#include <string>

#include "controller/core/controller.hpp"
#include "hal/sim/world.hpp"

namespace magellan::app {

// ISO-8601 UTC time now, for run records.
std::string utc_now();

// Loads the map stored in db_path into the controller when the file exists and holds one.
// Returns false when there is no such file or no map in it. Throws when the file cannot be
// used or holds another world's map (a place of the world is missing from it).
bool load_taught_map(const std::string& db_path, const sim::World& world,
                     controller::core::Controller& ctl);

// True when db_path exists and holds a taught map.
bool has_taught_map(const std::string& db_path);

// Writes the controller's taught map (rooms, places, transforms, links) to db_path in one
// transaction, with a run record. Refuses to overwrite a stored map unless replace.
void save_taught_map(const std::string& db_path, bool replace, const sim::World& world,
                     std::uint64_t seed, const std::string& options,
                     const controller::core::Controller& ctl);

}  // namespace magellan::app

// The host's side of storage (DESIGN.md section 11): the controller never touches SQLite; the
// host writes what teaching produced and loads a taught map into a new controller before
// its first tick.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "controller/app/teaching.hpp"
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

// The map a run works on: loaded from db_path when that file holds one (the report then gives
// its rooms and places, and loaded), else taught in memory with progress on the terminal.
TeachReport load_or_teach(const std::string& db_path, sim::Simulator& sim,
                          controller::core::Controller& ctl, Host& host);

// True when db_path exists and holds a taught map.
bool has_taught_map(const std::string& db_path);

// Persists teaching as it happens: each room grid after the sweep that added to it, each
// place when it is taught, one transaction per event batch; the room transforms and links
// when teaching ends. A crash loses at most the sweep in progress.
class TeachingWriter {
 public:
  // Opens (creating) db_path; refuses a stored map unless replace, which clears it first.
  TeachingWriter(const std::string& db_path, bool replace, const sim::World& world,
                 std::uint64_t seed, const std::string& options);
  ~TeachingWriter();
  TeachingWriter(const TeachingWriter&) = delete;
  TeachingWriter& operator=(const TeachingWriter&) = delete;

  // Takes one event the controller emitted (call after the tick that emitted it).
  void on_event(const controller::core::Event& e, const controller::core::Controller& ctl);
  // Writes transforms and links, and rewrites every grid as it ended.
  void finish(const controller::core::Controller& ctl);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes every room grid of the controller's map over the stored one (the grids continuous
// localization adapted), with a run record, in one transaction. The database must hold the
// map the controller loaded.
void save_room_grids(const std::string& db_path, const sim::World& world, std::uint64_t seed,
                     const std::string& options, const controller::core::Controller& ctl);

// Writes the controller's taught map (rooms, places, transforms, links) to db_path in one
// transaction, with a run record. Refuses to overwrite a stored map unless replace.
void save_taught_map(const std::string& db_path, bool replace, const sim::World& world,
                     std::uint64_t seed, const std::string& options,
                     const controller::core::Controller& ctl);

}  // namespace magellan::app

// The host's side of storage: the controller never touches SQLite; the host writes what
// teaching produced and loads a taught map into a new controller before its first tick
// (Controller::load, docs/architecture.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"

namespace magellan::host {

// ISO-8601 UTC time now, for run records.
std::string utc_now();

// Who writes to the database: the world the run is about, its seed and the options that
// reproduce it, kept in the run record.
struct RunInfo {
  std::string world;
  std::uint64_t seed = 0;
  std::string options;
};

// What a host expects of a stored map: the world it was taught from and the places that
// world has (a map without one of them was taught from another world).
struct MapExpectation {
  std::string world;
  std::vector<std::string> places;
};

// Loads the map stored in db_path into the controller (its load step, before the first tick)
// when the file exists and holds one. Returns false when there is no such file or no map in
// it. Throws when the file cannot be used, when the map fails the checks of `db check`
// (storage::require_sound_map: damage, unfinished teaching), or lacks a place the expectation
// names. generation, when given, receives the map's generation, for save_room_grids.
bool load_taught_map(const std::string& db_path, const MapExpectation& expected,
                     controller::core::Controller& ctl, std::int64_t* generation = nullptr);

// True when db_path exists and holds rooms of a taught map (finished or not).
bool has_taught_map(const std::string& db_path);

enum class StoredMap {
  kNone,        // no file, or no map in it
  kUnfinished,  // a teach stored part of a map and did not finish: no usable map
  kWhole,       // a taught map
};
StoredMap stored_map(const std::string& db_path);

// Persists teaching. A first map is stored as it happens -- each room grid after the sweep
// that added to it, each place when it is taught, one transaction per event, marked
// unfinished (storage::MapStore::teaching_unfinished) until finish() writes the transforms and
// links -- so a crash loses at most the sweep in progress and never leaves a part of a map
// that passes for a whole one. With replace nothing is written until finish(), which swaps
// the old map for the new one in one transaction: killed at any moment, the file holds the
// old map or the new one, whole. Either way a write refuses when another program changed the
// map since this writer's last write.
class TeachingWriter {
 public:
  // Opens (creating) db_path; refuses a stored whole map unless replace. An unfinished map
  // is cleared (it is no map).
  TeachingWriter(const std::string& db_path, bool replace, const RunInfo& run);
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
// localization adapted), with a run record, in one transaction. The database must still hold
// the map the controller loaded: its generation must be loaded_generation (what
// load_taught_map reported), else nothing is written and this throws -- a map taught again,
// imported or adapted by another run meanwhile is never mixed with these grids.
void save_room_grids(const std::string& db_path, const RunInfo& run,
                     const controller::core::Controller& ctl, std::int64_t loaded_generation);

// Writes the controller's taught map (rooms, places, transforms, links) to db_path in one
// transaction, with a run record. Refuses to overwrite a stored map unless replace.
void save_taught_map(const std::string& db_path, bool replace, const RunInfo& run,
                     const controller::core::Controller& ctl);

}  // namespace magellan::host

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
// it. Throws when the file cannot be used or lacks a place the expectation names.
bool load_taught_map(const std::string& db_path, const MapExpectation& expected,
                     controller::core::Controller& ctl);

// True when db_path exists and holds a taught map.
bool has_taught_map(const std::string& db_path);

// Persists teaching as it happens: each room grid after the sweep that added to it, each
// place when it is taught, one transaction per event; the room transforms and links when
// teaching ends. A crash loses at most the sweep in progress.
class TeachingWriter {
 public:
  // Opens (creating) db_path; refuses a stored map unless replace, which clears it first.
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
// localization adapted), with a run record, in one transaction. The database must hold the
// map the controller loaded.
void save_room_grids(const std::string& db_path, const RunInfo& run,
                     const controller::core::Controller& ctl);

// Writes the controller's taught map (rooms, places, transforms, links) to db_path in one
// transaction, with a run record. Refuses to overwrite a stored map unless replace.
void save_taught_map(const std::string& db_path, bool replace, const RunInfo& run,
                     const controller::core::Controller& ctl);

}  // namespace magellan::host

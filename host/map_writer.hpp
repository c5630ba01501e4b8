// Keeps a database in step with a map an operator teaches on top of what was loaded (the
// console): each room grid after the sweep that added to it, each place when it is taught,
// each room transform and link as the controller reports it, and each change of a link's
// confidence navigation learns (a row of link_events), one transaction per event, so
// what was taught is in the file for `magellan` at once. The controller has no command to
// forget a place or a link; those removals are written here, and the host then reloads the
// controller from the file.
#pragma once

#include <memory>
#include <string>

#include "controller/core/controller.hpp"
#include "host/map_database.hpp"

namespace magellan::host {

class MapWriter {
 public:
  // Opens (creating) db_path, keeping any map it holds, and records the run.
  MapWriter(const std::string& db_path, const RunInfo& run);
  ~MapWriter();
  MapWriter(const MapWriter&) = delete;
  MapWriter& operator=(const MapWriter&) = delete;

  // Takes one event the controller emitted (call after the tick that emitted it).
  void on_event(const controller::core::Event& e, const controller::core::Controller& ctl);

  // Removes a place with its links and their history; false when the file has no such place.
  bool remove_place(const std::string& name);
  // Removes the link from -> to with its history; false when the file has no such link.
  bool remove_link(const std::string& from, const std::string& to);

  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace magellan::host

// The adaptive network's history on disk: every LinkConfidenceChanged the controller emits
// becomes a row of link_events (with its run) and the link's new confidence, as it happens
// (docs/storage.md, docs/navigation.md). And the tables `magellan links` prints.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "controller/core/controller.hpp"
#include "host/map_database.hpp"

namespace magellan::host {

class LinkLog {
 public:
  // Opens db_path (which must hold the map the controller loaded) and records a run.
  LinkLog(const std::string& db_path, const RunInfo& run);
  ~LinkLog();
  LinkLog(const LinkLog&) = delete;
  LinkLog& operator=(const LinkLog&) = delete;

  // Takes one event (after the tick that emitted it); writes confidence changes.
  void on_event(const controller::core::Event& e, const controller::core::Controller& ctl);
  std::int64_t run_id() const;
  int written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The network's links with their confidences and counts (the link_confidence view), and
// with history every change of each link, as text tables.
std::string links_report(const std::string& db_path, bool history);

}  // namespace magellan::host

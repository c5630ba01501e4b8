// The adaptive network's history on disk: every LinkConfidenceChanged the controller emits
// becomes a row of link_events (with its run) and the link's new confidence, as it happens
// (docs/storage.md, docs/navigation.md). And the tables `magellan links` prints.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "controller/core/controller.hpp"
#include "host/map_database.hpp"
#include "storage/records.hpp"

namespace magellan::storage {
class Database;
}

namespace magellan::host {

// The outcome a LinkConfidenceChanged records in link_events.
storage::LinkOutcome link_outcome(controller::navigation::ChangeReason reason);

// Writes one LinkConfidenceChanged as a row of link_events of run `run` (and the link's new
// confidence); the map names its places.
void record_confidence_change(storage::Database& db, std::int64_t run,
                              const controller::core::LinkConfidenceChanged& c,
                              const controller::core::Controller& ctl);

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

// The adaptive place network as stored (docs/storage.md): directed links with their
// confidence and traversal counts, and link_events, the history of every confidence change.
// The controller decides the new confidence; this store records it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace magellan::storage {

class NetworkStore {
 public:
  explicit NetworkStore(Database& db) : db_(db) {}  // borrows db

  // Adds the link from -> to, or overwrites its confidence and counts. Both places must exist
  // and the confidence must be in (0, 1]. Writes no event (this is not a traversal).
  void upsert_link(const LinkRecord& link);
  std::optional<LinkRecord> read_link(const std::string& from, const std::string& to);
  // Every link, ordered by from and to place names.
  std::vector<LinkRecord> read_links();
  // Removes the link and its history; false when there was none.
  bool remove_link(const std::string& from, const std::string& to);

  // Records a traversal of an existing link: counts one success or failure (a recovery
  // counts nothing), sets the
  // confidence the controller computed, and appends the event (confidence before = the
  // stored one), all in one step. run_id 0 = outside a recorded run. Returns the event.
  LinkEvent apply_outcome(std::int64_t run_id, std::int64_t tick, const std::string& from,
                          const std::string& to, LinkOutcome outcome, double confidence_after);

  // The events of one link, oldest first.
  std::vector<LinkEvent> history(const std::string& from, const std::string& to);
  // Every event of one run, in the order they were recorded.
  std::vector<LinkEvent> run_history(std::int64_t run_id);

 private:
  std::int64_t place_id(const std::string& name);  // throws when missing
  std::vector<LinkEvent> events(const char* where, std::int64_t key);

  Database& db_;
};

}  // namespace magellan::storage

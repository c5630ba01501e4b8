// The confidence history of one link as the database holds it (link_events), for the Network
// window's hover: read when the operator points at another link, and again after a second,
// since `magellan navigate` may be writing the same file meanwhile.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "storage/records.hpp"

namespace magellan::storage {
class Database;
}

namespace magellan::console {

class LinkHistory {
 public:
  explicit LinkHistory(std::string db_path);
  ~LinkHistory();

  // The events of from -> to, oldest first (empty when the file cannot be read: error()).
  const std::vector<storage::LinkEvent>& of(const std::string& from, const std::string& to) const;
  const std::string& error() const { return error_; }

 private:
  std::string path_;
  mutable std::unique_ptr<storage::Database> db_;  // opened read-only on first use
  mutable std::string from_, to_;
  mutable std::vector<storage::LinkEvent> events_;
  mutable std::chrono::steady_clock::time_point read_at_;
  mutable std::string error_;
};

}  // namespace magellan::console

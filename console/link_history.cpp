#include "console/link_history.hpp"

#include <exception>

#include "storage/database.hpp"
#include "storage/network_store.hpp"

namespace magellan::console {

LinkHistory::LinkHistory(std::string db_path) : path_(std::move(db_path)) {}
LinkHistory::~LinkHistory() = default;

const std::vector<storage::LinkEvent>& LinkHistory::of(const std::string& from, const std::string& to) const {
  const auto now = std::chrono::steady_clock::now();
  if (from == from_ && to == to_ && now - read_at_ < std::chrono::seconds(1)) return events_;
  from_ = from;
  to_ = to;
  read_at_ = now;
  events_.clear();
  try {
    if (!db_) db_ = std::make_unique<storage::Database>(path_, storage::OpenMode::kReadOnly);
    events_ = storage::NetworkStore(*db_).history(from, to);
    error_.clear();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  return events_;
}

}  // namespace magellan::console

// Counts the controller's failsafe events of a run (docs/faults.md) by what they say, for
// reports: "sensor excluded: sonar 3 stuck", "input stale", "sweep failed: turret stalled".
#pragma once

#include <map>
#include <string>

#include "controller/core/messages.hpp"

namespace magellan::host {

// The event's failsafe description, "" for an event that is not a failsafe's.
std::string failsafe_key(const controller::core::Event& e);

class FailsafeTally {
 public:
  void record(const controller::core::Event& e);
  const std::map<std::string, int>& counts() const { return counts_; }
  int total() const;
  // "key x n; key x n" (or "none").
  std::string summary() const;

 private:
  std::map<std::string, int> counts_;
};

}  // namespace magellan::host

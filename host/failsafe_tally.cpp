#include "host/failsafe_tally.hpp"

namespace magellan::host {

namespace cc = controller::core;

namespace {

std::string sensors(cc::SensorKind kind, int first, int count) {
  std::string s = cc::to_string(kind);
  if (count == 0) return s;
  // Appended piece by piece: `" " + std::to_string(...)` draws a false -Wrestrict from GCC 12.
  s += ' ';
  s += std::to_string(first);
  if (count > 1) {
    s += '-';
    s += std::to_string(first + count - 1);
  }
  return s;
}

struct Key {
  std::string operator()(const cc::SweepFailed& m) const { return std::string("sweep failed: ") + cc::to_string(m.reason); }
  std::string operator()(const cc::FrameRejected& m) const { return std::string("frames rejected: ") + cc::to_string(m.reason); }
  std::string operator()(const cc::ReadingsDropped&) const { return "readings dropped"; }
  std::string operator()(const cc::FramesMissed&) const { return "frames missed"; }
  std::string operator()(const cc::InputStale&) const { return "input stale (stopped)"; }
  std::string operator()(const cc::InputRestored&) const { return "input restored"; }
  std::string operator()(const cc::SensorExcluded& m) const {
    return "excluded: " + sensors(m.kind, m.first, m.count) + " " + cc::to_string(m.fault);
  }
  std::string operator()(const cc::SensorRestored& m) const { return "restored: " + sensors(m.kind, m.first, m.count); }
  template <typename T>
  std::string operator()(const T&) const { return ""; }
};

}  // namespace

std::string failsafe_key(const cc::Event& e) { return std::visit(Key{}, e.body); }

void FailsafeTally::record(const cc::Event& e) {
  const std::string k = failsafe_key(e);
  if (!k.empty()) ++counts_[k];
}

int FailsafeTally::total() const {
  int n = 0;
  for (const auto& [k, c] : counts_) n += c;
  return n;
}

std::string FailsafeTally::summary() const {
  std::string s;
  for (const auto& [k, c] : counts_) s += (s.empty() ? "" : "; ") + k + " x" + std::to_string(c);
  return s.empty() ? "none" : s;
}

}  // namespace magellan::host

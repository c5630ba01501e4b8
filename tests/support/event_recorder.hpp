// Records the events a controller emits so a test can assert on them, as F Prime's component
// tester does: how many of a kind, the last of a kind, all of a kind.
#pragma once

#include <cstddef>
#include <vector>

#include "controller/core/messages.hpp"
#include "host/run_loop.hpp"

namespace magellan::test {

class EventRecorder {
 public:
  using Event = controller::core::Event;
  using EventType = controller::core::EventType;

  void record(const Event& e) { events_.push_back(e); }
  // A sink for RunLoop::step that records every event.
  host::RunLoop::EventSink sink() {
    return [this](const Event& e) { record(e); };
  }

  int count(EventType t) const {
    int n = 0;
    for (const Event& e : events_) n += e.type() == t;
    return n;
  }
  template <typename T>
  int count() const {
    int n = 0;
    for (const Event& e : events_) n += e.get<T>() != nullptr;
    return n;
  }
  // The last event of a kind (its payload), or nullptr.
  template <typename T>
  const T* last_of() const {
    for (auto it = events_.rbegin(); it != events_.rend(); ++it)
      if (const T* p = it->template get<T>()) return p;
    return nullptr;
  }
  const Event* last(EventType t) const {
    for (auto it = events_.rbegin(); it != events_.rend(); ++it)
      if (it->type() == t) return &*it;
    return nullptr;
  }
  template <typename T>
  std::vector<T> all_of() const {
    std::vector<T> out;
    for (const Event& e : events_)
      if (const T* p = e.get<T>()) out.push_back(*p);
    return out;
  }
  const std::vector<Event>& events() const { return events_; }
  std::size_t size() const { return events_.size(); }
  void clear() { events_.clear(); }

 private:
  std::vector<Event> events_;
};

}  // namespace magellan::test

// A FIFO whose storage is reserved once at construction: push never allocates and fails
// (returns false) when full, so a burst of events can be counted, not grown (docs/architecture.md).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace magellan::controller::base {

template <typename T>
class FixedQueue {
 public:
  explicit FixedQueue(std::size_t capacity) : slots_(capacity) {
    if (capacity == 0) throw std::invalid_argument("FixedQueue capacity must be positive");
  }
  FixedQueue(const FixedQueue&) = delete;
  FixedQueue& operator=(const FixedQueue&) = delete;

  std::size_t capacity() const { return slots_.size(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == slots_.size(); }

  bool push(const T& v) {
    if (full()) return false;
    slots_[(head_ + size_) % slots_.size()] = v;
    ++size_;
    return true;
  }
  // Removes the oldest element into out; false when empty.
  bool pop(T& out) {
    if (empty()) return false;
    out = slots_[head_];
    head_ = (head_ + 1) % slots_.size();
    --size_;
    return true;
  }
  const T& operator[](std::size_t i) const { return slots_[(head_ + i) % slots_.size()]; }
  void clear() { head_ = size_ = 0; }

 private:
  std::vector<T> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace magellan::controller::base

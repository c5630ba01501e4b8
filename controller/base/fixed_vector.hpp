// A vector whose storage is reserved once at construction: push_back never allocates and
// refuses (returns false) when full, so a tick can fill it without touching the heap
// (the fixed-memory rule, docs/architecture.md). Beside FixedQueue for the FIFOs.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace magellan::controller::base {

template <typename T>
class FixedVector {
 public:
  explicit FixedVector(std::size_t capacity = 0) { items_.reserve(capacity); }
  FixedVector(const FixedVector&) = delete;
  FixedVector& operator=(const FixedVector&) = delete;
  FixedVector(FixedVector&&) noexcept = default;
  FixedVector& operator=(FixedVector&&) noexcept = default;

  std::size_t capacity() const { return items_.capacity(); }
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  bool full() const { return items_.size() == items_.capacity(); }

  // Appends v; false (and nothing appended) when full.
  bool push_back(const T& v) {
    if (full()) return false;
    items_.push_back(v);
    return true;
  }
  void pop_back() { items_.pop_back(); }
  void clear() { items_.clear(); }
  // Sets the size to n (n <= capacity, checked: false and unchanged beyond), new elements
  // value-initialized.
  bool resize(std::size_t n) {
    if (n > capacity()) return false;
    items_.resize(n);
    return true;
  }
  // Replaces the contents with n copies of v; false and unchanged when n > capacity.
  bool assign(std::size_t n, const T& v) {
    if (n > capacity()) return false;
    items_.assign(n, v);
    return true;
  }
  template <typename It>
  bool assign(It first, It last) {
    if (static_cast<std::size_t>(last - first) > capacity()) return false;
    items_.assign(first, last);
    return true;
  }

  T& operator[](std::size_t i) { return items_[i]; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  T& back() { return items_.back(); }
  const T& back() const { return items_.back(); }
  auto begin() { return items_.begin(); }
  auto end() { return items_.end(); }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }
  T* data() { return items_.data(); }
  const T* data() const { return items_.data(); }
  std::span<const T> view() const { return {items_.data(), items_.size()}; }

 private:
  // A std::vector that is reserved once and never grows past its capacity: every call above
  // that could reallocate is guarded by the capacity check.
  std::vector<T> items_;
};

}  // namespace magellan::controller::base

// A counting global operator new for the test executable, to prove that tick() and the other
// per-period calls allocate nothing (docs/architecture.md).
#pragma once

#include <cstdint>

namespace magellan::test {

// Allocations made anywhere in the process since it started.
std::uint64_t allocation_count();

// Counts allocations between construction and allocations().
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  std::uint64_t allocations() const { return allocation_count() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace magellan::test

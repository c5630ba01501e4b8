// FNV-1a over 64-bit words: each value of up to 8 bytes, zero-extended, is one step (a multiply
// per value instead of one per byte), the values dealt round four independent lanes so that
// the multiplies need not wait for each other, the lanes and the count folded at the end. For the state hashes of arrays that change every tick --
// sensor health's channels, the obstacle memory, the sonar gate's bins -- where hashing byte by
// byte cost a fifth of a recorded run's processor time. Not the same hash as Fnv1a.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace magellan::hal {

class WordHash {
 public:
  template <typename T>
  void add(const T& v) {
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= 8);
    std::uint64_t w = 0;
    std::memcpy(&w, &v, sizeof(T));
    std::uint64_t& lane = lanes_[n_++ & 3u];
    lane = (lane ^ w) * kPrime;
  }
  std::uint64_t value() const {
    std::uint64_t h = 0xCBF29CE484222325ull;
    for (const std::uint64_t l : lanes_) h = (h ^ l) * kPrime;
    return (h ^ n_) * kPrime;
  }

 private:
  static constexpr std::uint64_t kPrime = 0x100000001B3ull;
  std::uint64_t lanes_[4] = {0xCBF29CE484222325ull, 0x84222325CBF29CE4ull, 0x9E3779B97F4A7C15ull,
                             0xC2B2AE3D27D4EB4Full};
  std::uint64_t n_ = 0;
};

}  // namespace magellan::hal

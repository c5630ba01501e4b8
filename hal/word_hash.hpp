// FNV-1a over 64-bit words: each value of up to 8 bytes, zero-extended, is one step (a multiply
// per value instead of one per byte), the values dealt round four independent lanes so that
// the multiplies need not wait for each other, the lanes and the count folded at the end. For
// the state hashes of what changes every tick -- evidence grids' cells, sensor health's
// channels, the obstacle memory, the sonar gate's bins -- where hashing byte by byte cost a
// fifth of a recorded run's processor time. Not the same hash as Fnv1a.
#pragma once

#include <cstddef>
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
  // The bytes [data, data + n) as words of 8, the last one zero-padded.
  void add_words(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    const auto one = [&] {
      std::uint64_t w;
      std::memcpy(&w, p, 8);
      add(w);
      p += 8, n -= 8;
    };
    while (n >= 8 && (n_ & 3u) != 0) one();
    // Whole rounds of the four lanes with the lanes in registers: the same steps as add().
    if (n >= 32) {
      std::uint64_t l0 = lanes_[0], l1 = lanes_[1], l2 = lanes_[2], l3 = lanes_[3];
      for (; n >= 32; p += 32, n -= 32, n_ += 4) {
        std::uint64_t w[4];
        std::memcpy(w, p, 32);
        l0 = (l0 ^ w[0]) * kPrime;
        l1 = (l1 ^ w[1]) * kPrime;
        l2 = (l2 ^ w[2]) * kPrime;
        l3 = (l3 ^ w[3]) * kPrime;
      }
      lanes_[0] = l0, lanes_[1] = l1, lanes_[2] = l2, lanes_[3] = l3;
    }
    while (n >= 8) one();
    if (n > 0) {
      std::uint64_t w = 0;
      std::memcpy(&w, p, n);
      add(w);
    }
  }
  // The lanes before the fold, for a hash that folds them its own way (the evidence grid's,
  // whose values recorded logs hold).
  const std::uint64_t (&lanes() const)[4] { return lanes_; }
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

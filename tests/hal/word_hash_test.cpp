// hal::WordHash, the word-at-a-time hash of the state hashes that run every tick.
#include <catch2/catch.hpp>

#include <cstdint>

#include "hal/word_hash.hpp"

using magellan::hal::WordHash;

namespace {

enum class Kind : std::uint8_t { kA, kB };

std::uint64_t hash_of(float f, int i, double d, bool b, Kind k) {
  WordHash w;
  w.add(f);
  w.add(i);
  w.add(d);
  w.add(b);
  w.add(k);
  return w.value();
}

}  // namespace

TEST_CASE("the word hash is the same for the same values and changes with any one of them", "[unit]") {
  const std::uint64_t base = hash_of(1.5f, 7, -2.25, false, Kind::kA);
  CHECK(hash_of(1.5f, 7, -2.25, false, Kind::kA) == base);
  CHECK(hash_of(1.5000001f, 7, -2.25, false, Kind::kA) != base);
  CHECK(hash_of(1.5f, 8, -2.25, false, Kind::kA) != base);
  CHECK(hash_of(1.5f, 7, -2.2500000000000004, false, Kind::kA) != base);
  CHECK(hash_of(1.5f, 7, -2.25, true, Kind::kA) != base);
  CHECK(hash_of(1.5f, 7, -2.25, false, Kind::kB) != base);
  CHECK(WordHash{}.value() != base);
}

TEST_CASE("the word hash depends on the order of the values", "[unit]") {
  WordHash ab, ba;
  ab.add(1), ab.add(2);
  ba.add(2), ba.add(1);
  CHECK(ab.value() != ba.value());
}

TEST_CASE("the word hash takes bytes as words of 8, the last one zero-padded", "[unit]") {
  const unsigned char bytes[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  WordHash words, one_by_one;
  words.add_words(bytes, sizeof bytes);
  one_by_one.add(std::uint64_t{0x0807060504030201ull});
  one_by_one.add(std::uint64_t{0x0C0B0A09ull});
  CHECK(words.value() == one_by_one.value());
}

TEST_CASE("add_words gives the hash of adding its words one by one, from any lane and length", "[unit]") {
  unsigned char bytes[203];
  for (std::size_t i = 0; i < sizeof bytes; ++i) bytes[i] = static_cast<unsigned char>(i * 37 + 11);
  for (int before = 0; before < 5; ++before) {
    for (std::size_t n : {0u, 7u, 8u, 31u, 32u, 33u, 64u, 95u, 203u}) {
      WordHash words, one_by_one;
      for (int k = 0; k < before; ++k) words.add(k), one_by_one.add(k);
      words.add_words(bytes, n);
      std::size_t i = 0;
      for (; i + 8 <= n; i += 8) {
        std::uint64_t w = 0;
        for (int b = 7; b >= 0; --b) w = (w << 8) | bytes[i + static_cast<std::size_t>(b)];
        one_by_one.add(w);
      }
      if (i < n) {
        std::uint64_t w = 0;
        for (std::size_t b = n; b-- > i;) w = (w << 8) | bytes[b];
        one_by_one.add(w);
      }
      INFO(before << " values before, " << n << " bytes");
      CHECK(words.value() == one_by_one.value());
      CHECK(words.lanes()[0] == one_by_one.lanes()[0]);
      CHECK(words.lanes()[3] == one_by_one.lanes()[3]);
    }
  }
}

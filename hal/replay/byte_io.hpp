// Little-endian fixed-width fields (docs/replay.md): a writer appending to a buffer reserved
// beforehand (no allocation while it fits), and a reader over bytes that throws LogError
// naming the field it could not read.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "hal/replay/log_error.hpp"

namespace magellan::hal::replay {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void flag(bool v) { u8(v ? 1 : 0); }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  // u16 length + bytes; longer strings are cut at 65535 bytes.
  void str(std::string_view s) {
    const std::size_t n = s.size() < 65535 ? s.size() : 65535;
    u16(static_cast<std::uint16_t>(n));
    bytes(s.data(), n);
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

class ByteReader {
 public:
  // `where` prefixes every error ("record 12 (byte 3456)").
  ByteReader(std::string_view bytes, std::string where) : b_(bytes), where_(std::move(where)) {}

  std::uint8_t u8(const char* field) { return static_cast<std::uint8_t>(le(1, field)); }
  std::uint16_t u16(const char* field) { return static_cast<std::uint16_t>(le(2, field)); }
  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(le(4, field)); }
  std::uint64_t u64(const char* field) { return le(8, field); }
  std::int32_t i32(const char* field) { return static_cast<std::int32_t>(u32(field)); }
  float f32(const char* field) { return std::bit_cast<float>(u32(field)); }
  double f64(const char* field) { return std::bit_cast<double>(u64(field)); }
  bool flag(const char* field) {
    const std::uint8_t v = u8(field);
    if (v > 1) fail(field, "is " + std::to_string(v) + ", not a flag (0 or 1)");
    return v == 1;
  }
  std::string_view take(std::size_t n, const char* field) {
    need(n, field);
    const std::string_view s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::string str(const char* field) { return std::string(take(u16(field), field)); }
  std::string_view rest() { return take(b_.size() - at_, "rest"); }
  bool done() const { return at_ == b_.size(); }
  std::size_t offset() const { return at_; }
  [[noreturn]] void fail(const char* field, const std::string& what) const {
    throw LogError(where_ + ": " + field + " " + what);
  }

 private:
  void need(std::size_t n, const char* field) const {
    if (b_.size() - at_ < n)
      fail(field, "is cut short (" + std::to_string(n) + " bytes needed, " + std::to_string(b_.size() - at_) + " left)");
  }
  std::uint64_t le(int n, const char* field) {
    need(static_cast<std::size_t>(n), field);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b_[at_ + i])) << (8 * i);
    at_ += static_cast<std::size_t>(n);
    return v;
  }
  std::string_view b_;
  std::size_t at_ = 0;
  std::string where_;
};

}  // namespace magellan::hal::replay

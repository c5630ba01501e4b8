// A short name held inline (place and room names in commands and events), so messages are
// plain data that move through the fixed queues without allocating.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace magellan::controller::base {

template <std::size_t N>
class FixedString {
 public:
  static constexpr std::size_t kMaxLength = N - 1;
  FixedString() = default;
  // Truncates beyond kMaxLength and remembers that it did (truncated()), so the receiver of a
  // message can refuse a name that did not fit; fits() tells callers at the edge beforehand.
  FixedString(std::string_view s) { assign(s); }  // NOLINT: implicit on purpose
  static constexpr bool fits(std::string_view s) { return s.size() <= kMaxLength; }

  void assign(std::string_view s) {
    len_ = static_cast<unsigned char>(std::min(s.size(), kMaxLength));
    truncated_ = s.size() > kMaxLength;
    std::copy_n(s.data(), len_, chars_.data());
    chars_[len_] = '\0';
  }
  bool truncated() const { return truncated_; }
  std::string_view view() const { return {chars_.data(), len_}; }
  const char* c_str() const { return chars_.data(); }
  bool empty() const { return len_ == 0; }
  bool operator==(const FixedString& o) const { return view() == o.view(); }
  bool operator==(std::string_view o) const { return view() == o; }

 private:
  std::array<char, N> chars_{};
  unsigned char len_ = 0;
  bool truncated_ = false;
};

using Name = FixedString<40>;

}  // namespace magellan::controller::base

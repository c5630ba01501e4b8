// Typed, validated access to a parsed TOML document. Every error names the file, the line
// and the key, and says what was expected (ConfigError). Used by every configuration and
// world parser so their messages read the same.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <utility>
#include <vector>

#include "hal/geometry.hpp"
#include "hal/io/config_error.hpp"

namespace magellan::hal::io {

class TomlReader {
 public:
  // Parses text; a syntax error becomes a ConfigError at the offending line.
  TomlReader(std::string_view text, std::string source_name);

  const toml::table& root() const { return root_; }
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const toml::node* at, const std::string& what) const;
  [[noreturn]] void fail_at_line(int line, const std::string& what) const;
  int line_of(const toml::node* n) const;

  // The table under key (required or optional), e.g. table(root(), "sonar").
  const toml::table& table(const toml::table& parent, std::string_view key) const;
  const toml::table* optional_table(const toml::table& parent, std::string_view key) const;
  // An array of tables ([[key]]); empty when absent unless required.
  std::vector<const toml::table*> tables(const toml::table& parent, std::string_view key,
                                         bool required) const;

  double number(const toml::table& t, std::string_view key) const;
  double number_or(const toml::table& t, std::string_view key, double fallback) const;
  // A number that must lie in [lo, hi].
  double number_in(const toml::table& t, std::string_view key, double lo, double hi) const;
  double number_in_or(const toml::table& t, std::string_view key, double lo, double hi,
                      double fallback) const;
  std::int64_t integer_in(const toml::table& t, std::string_view key, std::int64_t lo,
                          std::int64_t hi) const;
  std::int64_t integer_in_or(const toml::table& t, std::string_view key, std::int64_t lo,
                             std::int64_t hi, std::int64_t fallback) const;
  bool boolean_or(const toml::table& t, std::string_view key, bool fallback) const;
  // A non-empty string without NUL characters.
  std::string string(const toml::table& t, std::string_view key) const;
  // A string that names something: printable (no control characters) and at most
  // max_length bytes.
  std::string name(const toml::table& t, std::string_view key, std::size_t max_length) const;
  std::string string_or(const toml::table& t, std::string_view key, std::string fallback) const;
  std::vector<std::string> strings(const toml::table& t, std::string_view key) const;

  // [x, y] in metres.
  Vec2 point(const toml::table& t, std::string_view key) const;
  Vec2 point_value(const toml::node& n, std::string_view what) const;
  // [x, y, theta_deg]: poses are written with the heading in degrees, within
  // +-kMaxHeadingDeg, and wrapped into [-pi, pi).
  Pose2 pose(const toml::table& t, std::string_view key) const;
  static constexpr double kMaxHeadingDeg = 360.0;
  // [a, b]: two finite numbers (shape describes them for the message, e.g. "[length_m, width_m]").
  std::pair<double, double> pair(const toml::table& t, std::string_view key, std::string_view shape) const;
  // A finite number (an integer within +-2^53, or a float); what names it in messages.
  double number_value(const toml::node& n, std::string_view what) const;
  // [[x, y], [x, y], ...] with at least min_points points.
  std::vector<Vec2> points(const toml::table& t, std::string_view key, std::size_t min_points) const;

  // Rejects keys not in allowed (catches typos such as "radious").
  void only_keys(const toml::table& t, std::initializer_list<std::string_view> allowed,
                 std::string_view where) const;

 private:
  const toml::node& required(const toml::table& t, std::string_view key) const;
  void no_nul(const toml::node& n, std::string_view key, std::string_view s) const;
  std::string source_;
  toml::table root_;
};

}  // namespace magellan::hal::io

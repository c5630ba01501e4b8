#include "hal/io/toml_reader.hpp"

#include <cmath>

#include "hal/io/text_format.hpp"

namespace magellan::hal::io {

namespace {
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}
std::string fmt(double v) { return short_number(v); }
// Integers beyond 2^53 have no exact double: toml++ refuses to convert them, and a reader
// that took the empty result for 0 would silently move a wall to the origin.
constexpr std::int64_t kMaxExactInteger = std::int64_t{1} << 53;
}  // namespace

TomlReader::TomlReader(std::string_view text, std::string source_name)
    : source_(std::move(source_name)) {
  try {
    root_ = toml::parse(text, source_);
  } catch (const toml::parse_error& e) {
    throw ConfigError(source_, static_cast<int>(e.source().begin.line),
                      "TOML syntax error: " + std::string(e.description()));
  }
}

int TomlReader::line_of(const toml::node* n) const {
  return n ? static_cast<int>(n->source().begin.line) : 0;
}

void TomlReader::fail(const toml::node* at, const std::string& what) const {
  throw ConfigError(source_, line_of(at), what);
}
void TomlReader::fail_at_line(int line, const std::string& what) const {
  throw ConfigError(source_, line, what);
}

const toml::node& TomlReader::required(const toml::table& t, std::string_view key) const {
  const toml::node* n = t.get(key);
  if (!n) fail(&t, "missing key '" + std::string(key) + "'");
  return *n;
}

const toml::table& TomlReader::table(const toml::table& parent, std::string_view key) const {
  const toml::node& n = required(parent, key);
  if (!n.is_table()) fail(&n, "'" + std::string(key) + "' must be a table, found " + type_name(n));
  return *n.as_table();
}

const toml::table* TomlReader::optional_table(const toml::table& parent,
                                              std::string_view key) const {
  const toml::node* n = parent.get(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(n, "'" + std::string(key) + "' must be a table, found " + type_name(*n));
  return n->as_table();
}

std::vector<const toml::table*> TomlReader::tables(const toml::table& parent,
                                                   std::string_view key, bool req) const {
  std::vector<const toml::table*> out;
  const toml::node* n = parent.get(key);
  if (!n) {
    if (req) fail(&parent, "missing '[[" + std::string(key) + "]]' entries");
    return out;
  }
  const toml::array* arr = n->as_array();
  if (!arr) fail(n, "'" + std::string(key) + "' must be an array of tables ([[" + std::string(key) + "]])");
  for (const toml::node& e : *arr) {
    if (!e.is_table()) fail(&e, "each '" + std::string(key) + "' entry must be a table");
    out.push_back(e.as_table());
  }
  if (req && out.empty()) fail(n, "'" + std::string(key) + "' must not be empty");
  return out;
}

double TomlReader::number_value(const toml::node& n, std::string_view what) const {
  const std::string w(what);
  if (const auto* i = n.as_integer()) {
    const std::int64_t v = **i;
    if (v > kMaxExactInteger || v < -kMaxExactInteger)
      fail(&n, w + " = " + std::to_string(v) + " is too large: integers are read exactly only "
                   "within +-2^53 (9007199254740992), and no quantity here is anywhere near it");
    return static_cast<double>(v);
  }
  if (const auto* d = n.as_floating_point()) {
    if (!std::isfinite(**d))
      fail(&n, w + " must be a finite number, found " + fmt(**d));
    return **d;
  }
  fail(&n, w + " must be a number, found " + type_name(n));
}

double TomlReader::number(const toml::table& t, std::string_view key) const {
  return number_value(required(t, key), "'" + std::string(key) + "'");
}

double TomlReader::number_or(const toml::table& t, std::string_view key, double fallback) const {
  return t.contains(key) ? number(t, key) : fallback;
}

double TomlReader::number_in(const toml::table& t, std::string_view key, double lo,
                             double hi) const {
  const double v = number(t, key);
  if (v < lo || v > hi)
    fail(t.get(key), "'" + std::string(key) + "' = " + fmt(v) + " is out of range; expected " +
                         fmt(lo) + " to " + fmt(hi));
  return v;
}

double TomlReader::number_in_or(const toml::table& t, std::string_view key, double lo, double hi,
                                double fallback) const {
  return t.contains(key) ? number_in(t, key, lo, hi) : fallback;
}

std::int64_t TomlReader::integer_in(const toml::table& t, std::string_view key, std::int64_t lo,
                                    std::int64_t hi) const {
  const toml::node& n = required(t, key);
  if (!n.is_integer())
    fail(&n, "'" + std::string(key) + "' must be an integer, found " + type_name(n));
  const std::int64_t v = **n.as_integer();
  if (v < lo || v > hi)
    fail(&n, "'" + std::string(key) + "' = " + std::to_string(v) + " is out of range; expected " +
                 std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}

std::int64_t TomlReader::integer_in_or(const toml::table& t, std::string_view key,
                                       std::int64_t lo, std::int64_t hi,
                                       std::int64_t fallback) const {
  return t.contains(key) ? integer_in(t, key, lo, hi) : fallback;
}

bool TomlReader::boolean_or(const toml::table& t, std::string_view key, bool fallback) const {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  if (!n->is_boolean())
    fail(n, "'" + std::string(key) + "' must be true or false, found " + type_name(*n));
  return **n->as_boolean();
}

std::string TomlReader::string(const toml::table& t, std::string_view key) const {
  const toml::node& n = required(t, key);
  if (!n.is_string()) fail(&n, "'" + std::string(key) + "' must be a string, found " + type_name(n));
  std::string s = **n.as_string();
  if (s.empty()) fail(&n, "'" + std::string(key) + "' must not be empty");
  no_nul(n, key, s);
  return s;
}

void TomlReader::no_nul(const toml::node& n, std::string_view key, std::string_view s) const {
  // A NUL ends the string for every C interface it reaches (SQLite, the terminal).
  if (const auto at = s.find('\0'); at != std::string_view::npos)
    fail(&n, "'" + std::string(key) + "' contains a NUL character (\\u0000) after '" +
                 printable(s.substr(0, at)) + "'");
}

std::string TomlReader::name(const toml::table& t, std::string_view key, std::size_t max_length) const {
  std::string s = string(t, key);
  const toml::node& n = *t.get(key);
  for (const char c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      fail(&n, "'" + std::string(key) + "' '" + printable(s) + "' contains a control character; "
                   "names are printable text");
  if (s.size() > max_length)
    fail(&n, "'" + std::string(key) + "' '" + printable(s) + "' is " + std::to_string(s.size()) +
                 " bytes long; a name may be at most " + std::to_string(max_length) + " bytes");
  return s;
}

std::string TomlReader::string_or(const toml::table& t, std::string_view key,
                                  std::string fallback) const {
  return t.contains(key) ? string(t, key) : fallback;
}

std::vector<std::string> TomlReader::strings(const toml::table& t, std::string_view key) const {
  const toml::node& n = required(t, key);
  const toml::array* arr = n.as_array();
  if (!arr) fail(&n, "'" + std::string(key) + "' must be an array of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *arr) {
    if (!e.is_string()) fail(&e, "'" + std::string(key) + "' must hold only strings, found " + type_name(e));
    no_nul(e, key, **e.as_string());
    out.push_back(**e.as_string());
  }
  return out;
}

Vec2 TomlReader::point_value(const toml::node& n, std::string_view what) const {
  const toml::array* arr = n.as_array();
  if (!arr || arr->size() != 2 || !(*arr)[0].is_number() || !(*arr)[1].is_number())
    fail(&n, "'" + std::string(what) + "' must be a point [x, y] in metres");
  const std::string w = "'" + std::string(what) + "'";
  return {number_value((*arr)[0], w + " x"), number_value((*arr)[1], w + " y")};
}

Vec2 TomlReader::point(const toml::table& t, std::string_view key) const {
  return point_value(required(t, key), key);
}

Pose2 TomlReader::pose(const toml::table& t, std::string_view key) const {
  const toml::node& n = required(t, key);
  const toml::array* arr = n.as_array();
  if (!arr || arr->size() != 3 || !(*arr)[0].is_number() || !(*arr)[1].is_number() ||
      !(*arr)[2].is_number())
    fail(&n, "'" + std::string(key) + "' must be a pose [x_m, y_m, heading_deg]");
  const std::string w = "'" + std::string(key) + "'";
  const double x = number_value((*arr)[0], w + " x"), y = number_value((*arr)[1], w + " y");
  const double heading = number_value((*arr)[2], w + " heading");
  // Wrapping keeps [-180, 180); a heading far outside one turn is a slip (radians for
  // degrees, a lost decimal point) and would lose its precision in the wrap.
  if (std::abs(heading) > kMaxHeadingDeg)
    fail(&n, w + " heading " + fmt(heading) + " deg is out of range; expected -" +
                 fmt(kMaxHeadingDeg) + " to " + fmt(kMaxHeadingDeg));
  return {x, y, wrap_angle(deg_to_rad(heading))};
}

std::pair<double, double> TomlReader::pair(const toml::table& t, std::string_view key,
                                          std::string_view shape) const {
  const toml::node& n = required(t, key);
  const toml::array* arr = n.as_array();
  if (!arr || arr->size() != 2 || !(*arr)[0].is_number() || !(*arr)[1].is_number())
    fail(&n, "'" + std::string(key) + "' must be " + std::string(shape));
  const std::string w = "'" + std::string(key) + "'";
  return {number_value((*arr)[0], w + " [0]"), number_value((*arr)[1], w + " [1]")};
}

std::vector<Vec2> TomlReader::points(const toml::table& t, std::string_view key,
                                     std::size_t min_points) const {
  const toml::node& n = required(t, key);
  const toml::array* arr = n.as_array();
  if (!arr) fail(&n, "'" + std::string(key) + "' must be an array of points [[x, y], ...]");
  std::vector<Vec2> out;
  for (const toml::node& e : *arr) out.push_back(point_value(e, key));
  if (out.size() < min_points)
    fail(&n, "'" + std::string(key) + "' needs at least " + std::to_string(min_points) +
                 " points, found " + std::to_string(out.size()));
  return out;
}

void TomlReader::only_keys(const toml::table& t, std::initializer_list<std::string_view> allowed,
                           std::string_view where) const {
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (auto a : allowed) ok = ok || (k.str() == a);
    if (!ok) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(&v, "unknown key '" + std::string(k.str()) + "' in " + std::string(where) +
                   "; expected one of: " + list);
    }
  }
}

}  // namespace magellan::hal::io

#include "hal/io/map_server.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <cstdio>

#include "hal/io/config_error.hpp"
#include "hal/io/text_format.hpp"

namespace magellan::hal::io {


namespace {

constexpr int kMaxImageSide = 16384;  // px; bigger images are almost surely corrupt headers

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Drops a '#' comment that is not inside quotes.
std::string_view strip_comment(std::string_view s) {
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
      return s.substr(0, i);
    }
  }
  return s;
}

bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

int line_at(std::string_view text, std::size_t pos) {
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// Reads unsigned decimal header fields of a PGM, skipping whitespace and '#' comments.
class PgmCursor {
 public:
  PgmCursor(std::string_view bytes, std::size_t pos) : b_(bytes), pos_(pos) {}
  std::size_t pos() const { return pos_; }
  void skip_space_and_comments() {
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        ++pos_;
      } else {
        return;
      }
    }
  }
  // False when no digits follow (or the number is absurdly long).
  bool number(long& out) {
    skip_space_and_comments();
    const std::size_t start = pos_;
    long v = 0;
    while (pos_ < b_.size() && b_[pos_] >= '0' && b_[pos_] <= '9') {
      if (pos_ - start > 9) return false;
      v = v * 10 + (b_[pos_] - '0');
      ++pos_;
    }
    if (pos_ == start) return false;
    out = v;
    return true;
  }
  bool at_end() const { return pos_ >= b_.size(); }
  char peek() const { return b_[pos_]; }

 private:
  std::string_view b_;
  std::size_t pos_;
};

// An image or other binary file given as the YAML: say so instead of echoing its bytes.
void refuse_binary(std::string_view text, const std::string& source) {
  const std::size_t b = first_binary_byte(text);
  if (b == std::string_view::npos) return;
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[b]));
  throw ConfigError(source, line_at(text, b),
                    std::string("is not a text file (byte ") + byte +
                        "); a map YAML is a few 'key: value' lines (the image is the .pgm file it names)");
}

// The image file named by an 'image: ' value, quotes removed.
template <typename Fail>
std::string image_value(std::string_view v, const Fail& fail) {
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
    v = v.substr(1, v.size() - 2);
  if (v.empty()) fail("'image' must name the PGM file");
  return std::string(v);
}

// An 'origin: [x, y, yaw]' value.
template <typename Fail>
hal::Pose2 origin_value(std::string_view value, const Fail& fail) {
  if (value.size() < 2 || value.front() != '[' || value.back() != ']')
    fail("'origin' must be [x, y, yaw] (metres, metres, radians)");
  std::string_view inner = value.substr(1, value.size() - 2);
  double v[3];
  int n = 0;
  while (true) {
    const std::size_t comma = inner.find(',');
    const std::string_view item = inner.substr(0, comma);
    if (n == 3 || !parse_double(item, v[n])) fail("'origin' must be [x, y, yaw] (metres, metres, radians)");
    ++n;
    if (comma == std::string_view::npos) break;
    inner.remove_prefix(comma + 1);
  }
  if (n != 3) fail("'origin' must be [x, y, yaw] (metres, metres, radians)");
  return {v[0], v[1], hal::wrap_angle(v[2])};
}

void check_complete(const MapYaml& y, bool seen_image, bool seen_resolution, bool seen_origin,
                    const std::string& source) {
  if (!seen_image) throw ConfigError(source, 0, "missing key 'image'");
  if (!seen_resolution) throw ConfigError(source, 0, "missing key 'resolution'");
  if (!seen_origin) throw ConfigError(source, 0, "missing key 'origin'");
  if (y.free_thresh > y.occupied_thresh)
    throw ConfigError(source, 0, "'free_thresh' must not exceed 'occupied_thresh'");
}

}  // namespace

MapYaml parse_map_yaml(std::string_view text, const std::string& source) {
  refuse_binary(text, source);
  MapYaml y;
  bool seen_image = false, seen_resolution = false, seen_origin = false;
  std::vector<std::string> seen;
  int line_no = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(strip_comment(text.substr(begin, end - begin)));
    begin = end + 1;
    ++line_no;
    if (line.empty() || line == "---" || line == "...") continue;
    const auto fail = [&](const std::string& what) -> void { throw ConfigError(source, line_no, what); };
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) fail("expected 'key: value'");
    const std::string key(trim(line.substr(0, colon)));
    const std::string_view value = trim(line.substr(colon + 1));
    for (const auto& k : seen)
      if (k == key) fail("duplicate key '" + printable(key) + "'");
    seen.push_back(key);
    const auto number = [&](double lo, double hi) {
      double v = 0.0;
      if (!parse_double(value, v)) fail("'" + key + "' must be a number");
      if (v < lo || v > hi)
        fail("'" + key + "' = " + printable(value) + " is out of range; expected " +
             short_number(lo) + " to " + short_number(hi));
      return v;
    };
    if (key == "image") {
      y.image = image_value(value, fail);
      y.image_line = line_no;
      seen_image = true;
    } else if (key == "resolution") {
      y.resolution_m = number(1e-6, 1e3);
      if (y.resolution_m <= 0.0) fail("'resolution' must be positive");
      seen_resolution = true;
    } else if (key == "origin") {
      y.origin = origin_value(value, fail);
      seen_origin = true;
    } else if (key == "negate") {
      if (value == "0" || value == "false") y.negate = false;
      else if (value == "1" || value == "true") y.negate = true;
      else fail("'negate' must be 0 or 1");
    } else if (key == "occupied_thresh") {
      y.occupied_thresh = number(0.0, 1.0);
    } else if (key == "free_thresh") {
      y.free_thresh = number(0.0, 1.0);
    } else if (key == "mode") {
      // Walls come from the occupied threshold, which trinary and scale maps share.
      if (value != "trinary" && value != "scale")
        fail("'mode' must be trinary or scale (raw maps are not supported)");
    } else {
      fail("unknown key '" + printable(key) + "'; expected one of: image, resolution, origin, negate, "
           "occupied_thresh, free_thresh, mode");
    }
  }
  check_complete(y, seen_image, seen_resolution, seen_origin, source);
  return y;
}

PgmImage parse_pgm(std::string_view b, const std::string& source) {
  const auto fail = [&](const std::string& what) -> void { throw ConfigError(source, 0, what); };
  if (b.size() < 2 || b[0] != 'P' || (b[1] != '5' && b[1] != '2'))
    fail("not a PGM image: bad magic number (expected P5 or P2)");
  const bool binary = b[1] == '5';
  PgmCursor cur(b, 2);
  if (!cur.at_end() && cur.peek() != ' ' && cur.peek() != '\t' && cur.peek() != '\n' &&
      cur.peek() != '\r' && cur.peek() != '#')
    fail("not a PGM image: bad magic number (expected P5 or P2)");
  long w = 0, h = 0, maxval = 0;
  if (!cur.number(w)) fail("bad PGM header: expected the image width");
  if (!cur.number(h)) fail("bad PGM header: expected the image height");
  if (!cur.number(maxval)) fail("bad PGM header: expected the maximum grey value");
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
    fail("bad PGM header: image size " + std::to_string(w) + " x " + std::to_string(h) +
         " is out of range; expected 1 to " + std::to_string(kMaxImageSide) + " per side");
  if (maxval < 1 || maxval > 65535)
    fail("bad PGM header: maximum grey value " + std::to_string(maxval) +
         " is out of range; expected 1 to 65535");
  PgmImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.maxval = static_cast<int>(maxval);
  const std::size_t count = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // The samples are stored as they are read: memory follows the bytes there are, never the
  // size the header claims (a 20-byte file claiming 16384 x 16384 would take 512 MiB).
  if (binary) {
    // Exactly one whitespace byte separates the header from the samples.
    std::size_t pos = cur.pos();
    if (pos >= b.size() || !(b[pos] == ' ' || b[pos] == '\t' || b[pos] == '\n' || b[pos] == '\r'))
      fail("bad PGM header: expected whitespace after the maximum grey value");
    ++pos;
    const std::size_t bytes_per = maxval > 255 ? 2 : 1;
    const std::size_t need = count * bytes_per;
    if (b.size() - pos < need)
      fail("truncated PGM data: expected " + std::to_string(need) + " bytes of pixels, found " +
           std::to_string(b.size() - pos));
    img.pixels.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const auto hi = static_cast<unsigned char>(b[pos + i * bytes_per]);
      const std::uint16_t v = bytes_per == 1
          ? hi
          : static_cast<std::uint16_t>((hi << 8) | static_cast<unsigned char>(b[pos + 2 * i + 1]));
      if (v > maxval)
        fail("bad PGM data: pixel value " + std::to_string(v) + " exceeds the maximum grey value");
      img.pixels[i] = v;
    }
  } else {
    img.pixels.reserve(std::min(count, (b.size() - cur.pos()) / 2 + 1));  // a digit and a space each
    for (std::size_t i = 0; i < count; ++i) {
      long v = 0;
      if (!cur.number(v)) {
        cur.skip_space_and_comments();
        if (cur.at_end())
          fail("truncated PGM data: expected " + std::to_string(count) + " pixel values, found " +
               std::to_string(i));
        fail("bad PGM data: pixel " + std::to_string(i) + " is not a number");
      }
      if (v > maxval)
        fail("bad PGM data: pixel value " + std::to_string(v) + " exceeds the maximum grey value");
      img.pixels.push_back(static_cast<std::uint16_t>(v));
    }
  }
  return img;
}

std::vector<std::uint8_t> occupied_cells(const PgmImage& image, const MapYaml& yaml) {
  std::vector<std::uint8_t> occ(image.pixels.size(), 0);
  const double maxval = image.maxval;
  for (std::size_t i = 0; i < occ.size(); ++i) {
    const double v = image.pixels[i];
    const double p = yaml.negate ? v / maxval : (maxval - v) / maxval;
    occ[i] = p > yaml.occupied_thresh ? 1 : 0;
  }
  return occ;
}

}  // namespace magellan::hal::io

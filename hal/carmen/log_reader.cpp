// Reading CARMEN logs line by line (zlib for gzip and plain files alike).
#include "hal/carmen/log_reader.hpp"

#include <unistd.h>
#include <zlib.h>

#include <charconv>
#include <cstring>
#include <cmath>

#include "hal/io/config_error.hpp"
#include "hal/io/input_file.hpp"

namespace magellan::hal::carmen {

using hal::io::ConfigError;

void flaser_geometry(int beams, double* start_rad, double* step_rad) {
  *start_rad = -0.5 * kPi;
  if (beams == 180 || beams == 181) *step_rad = deg_to_rad(1.0);
  else if (beams == 360 || beams == 361) *step_rad = deg_to_rad(0.5);
  else if (beams == 720 || beams == 721) *step_rad = deg_to_rad(0.25);
  else *step_rad = beams > 1 ? kPi / (beams - 1) : 0.0;
}

namespace {

// The whitespace-separated fields of one line, read with file:line errors.
class Fields {
 public:
  Fields(std::string_view text, const std::string& source, int line) : source_(source), line_(line) {
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
      const std::size_t b = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r') ++i;
      if (i > b) fields_.push_back(text.substr(b, i - b));
    }
  }
  std::size_t size() const { return fields_.size(); }
  std::string_view operator[](std::size_t i) const { return fields_[i]; }

  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(source_, line_, std::string(fields_[0]) + ": " + what);
  }
  // Field i as a finite number; `what` names it in the error.
  double number(std::size_t i, const std::string& what) const {
    if (i >= fields_.size()) fail("the line ends before " + what);
    const std::string_view f = fields_[i];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (ec != std::errc() || end != f.data() + f.size()) fail(what + " ('" + std::string(f) + "') is not a number");
    if (!std::isfinite(v)) fail(what + " ('" + std::string(f) + "') is not finite");
    return v;
  }
  // Field i as a whole count in [0, max].
  int count(std::size_t i, const std::string& what, int max) const {
    const double v = number(i, what);
    if (v != std::floor(v) || v < 0 || v > max)
      fail(what + " ('" + std::string(fields_[i]) + "') is not a count from 0 to " + std::to_string(max));
    return static_cast<int>(v);
  }
  Pose2 pose(std::size_t i, const std::string& what) const {
    return {number(i, what + " x"), number(i + 1, what + " y"), number(i + 2, what + " theta")};
  }
  std::vector<float> ranges(std::size_t i, int n) const {
    if (i + static_cast<std::size_t>(n) > fields_.size())
      fail("expected " + std::to_string(n) + " ranges, the line has " + std::to_string(fields_.size() - i));
    std::vector<float> r(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const double v = number(i + static_cast<std::size_t>(k), "range " + std::to_string(k + 1));
      if (v < 0.0) fail("range " + std::to_string(k + 1) + " (" + std::string(fields_[i + static_cast<std::size_t>(k)]) + ") is negative");
      r[static_cast<std::size_t>(k)] = static_cast<float>(v);
    }
    return r;
  }

 private:
  std::vector<std::string_view> fields_;
  const std::string& source_;
  int line_;
};

constexpr int kMaxBeams = 100000;

LaserScan parse_flaser(const Fields& f, int line) {
  LaserScan s;
  s.line = line;
  const int n = f.count(1, "beam count", kMaxBeams);
  if (n == 0) f.fail("a scan without beams");
  s.ranges = f.ranges(2, n);
  const std::size_t p = 2 + static_cast<std::size_t>(n);
  s.laser = f.pose(p, "pose");
  s.robot = s.laser;
  s.odometry = f.pose(p + 3, "odometry");
  s.timestamp_s = f.number(p + 6, "timestamp");
  flaser_geometry(n, &s.start_rad, &s.step_rad);
  return s;
}

LaserScan parse_robotlaser(const Fields& f, int line) {
  LaserScan s;
  s.line = line;
  s.robot_laser = true;
  s.start_rad = f.number(2, "start angle");
  const double fov = f.number(3, "field of view");
  s.step_rad = f.number(4, "angular resolution");
  s.max_range_m = f.number(5, "maximum range");
  const int n = f.count(8, "beam count", kMaxBeams);
  if (n == 0) f.fail("a scan without beams");
  if (!(s.step_rad > 0.0) || !(fov > 0.0)) f.fail("field of view and angular resolution must be positive");
  if (!(s.max_range_m > 0.0)) f.fail("maximum range must be positive");
  s.ranges = f.ranges(9, n);
  const std::size_t e = 9 + static_cast<std::size_t>(n);
  const int remissions = f.count(e, "remission count", kMaxBeams);
  const std::size_t p = e + 1 + static_cast<std::size_t>(remissions);
  s.laser = f.pose(p, "laser pose");
  s.robot = f.pose(p + 3, "robot pose");
  s.odometry = s.robot;
  // tv rv forward_safety side_safety turn_axis, then the timestamp.
  s.timestamp_s = f.number(p + 11, "timestamp");
  return s;
}

OdometryRecord parse_odom(const Fields& f, int line) {
  OdometryRecord o;
  o.line = line;
  o.pose = f.pose(1, "pose");
  o.tv_mps = f.number(4, "tv");
  o.rv_radps = f.number(5, "rv");
  f.number(6, "accel");
  o.timestamp_s = f.number(7, "timestamp");
  return o;
}

}  // namespace

bool parse_line(std::string_view text, const std::string& source, int line, Record* out) {
  const Fields f(text, source, line);
  if (f.size() == 0 || f[0][0] == '#') return false;
  if (f[0] == "FLASER") {
    *out = parse_flaser(f, line);
  } else if (f[0] == "ROBOTLASER1") {
    *out = parse_robotlaser(f, line);
  } else if (f[0] == "ODOM") {
    *out = parse_odom(f, line);
  } else if (f[0] == "PARAM") {
    if (f.size() < 3) f.fail("expected a name and a value");
    *out = Param{line, std::string(f[1]), std::string(f[2])};
  } else {
    return false;
  }
  return true;
}

struct LogReader::Gz {
  gzFile file = nullptr;
  std::vector<char> buffer = std::vector<char>(1 << 16);
  std::size_t pos = 0, end = 0;
  ~Gz() {
    if (file) gzclose(file);
  }
};

LogReader::LogReader(const std::string& path) : path_(path), gz_(std::make_unique<Gz>()) {
  // zlib reads the descriptor that was checked, not the path a second time.
  const int fd = io::open_input_file(path, io::kMaxCarmenLogBytes, "CARMEN log");
  gz_->file = gzdopen(fd, "rb");
  if (!gz_->file) {
    ::close(fd);
    throw ConfigError(path, 0, "cannot open the log");
  }
}

LogReader::~LogReader() = default;

bool LogReader::read_line(std::string* text) {
  text->clear();
  while (!eof_) {
    Gz& g = *gz_;
    if (g.pos == g.end) {
      const int n = gzread(g.file, g.buffer.data(), static_cast<unsigned>(g.buffer.size()));
      int code = Z_OK;
      const char* message = gzerror(g.file, &code);
      // A gzip stream cut short ends the log like a plain file cut mid-line.
      if (n < 0 || (code != Z_OK && code != Z_STREAM_END)) {
        if (code != Z_BUF_ERROR) throw ConfigError(path_, line_ + 1, std::string("cannot read the log: ") + message);
        truncated_ = true;
      }
      if (n <= 0) {
        eof_ = true;
        break;
      }
      g.pos = 0;
      g.end = static_cast<std::size_t>(n);
    }
    const char* b = g.buffer.data() + g.pos;
    const char* e = g.buffer.data() + g.end;
    const char* nl = static_cast<const char*>(memchr(b, '\n', static_cast<std::size_t>(e - b)));
    if (nl) {
      text->append(b, nl);
      g.pos += static_cast<std::size_t>(nl - b) + 1;
      ++line_;
      return true;
    }
    text->append(b, e);
    g.pos = g.end;
    if (text->size() > io::kMaxCarmenLineBytes)
      throw ConfigError(path_, line_ + 1, "a line longer than " + io::byte_size(io::kMaxCarmenLineBytes) +
                                              ": not a CARMEN log");
  }
  // What follows the last newline is a line cut short: not read.
  if (!text->empty()) truncated_ = true;
  return false;
}

bool LogReader::next(Record* out) {
  std::string text;
  while (read_line(&text))
    if (parse_line(text, path_, line_, out)) return true;
  return false;
}

}  // namespace magellan::hal::carmen

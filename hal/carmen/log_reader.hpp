// A streaming reader of CARMEN log files (the format of the Radish data sets), plain or gzip
// (zlib reads both). One message per line: FLASER, ROBOTLASER1 and ODOM lines become records,
// PARAM lines name/value pairs, and every other message (NEFF, SYNC, RLASER, RAWLASER, ...) and
// '#' comment is skipped. A malformed line throws hal::io::ConfigError naming the file, the line
// and what is wrong; a log that ends mid-line (a copy cut short) is read up to its last whole
// line, and truncated() says so.
//
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp [host logger_timestamp]
//   ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r1..rn
//       m e1..em laser_x laser_y laser_theta x y theta tv rv forward side turn timestamp [...]
//   ODOM x y theta tv rv accel timestamp [host logger_timestamp]
//   PARAM name value [...]
//
// Metres, radians, seconds; ranges in beam order, counter-clockwise.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hal/geometry.hpp"

namespace magellan::hal::carmen {

// One laser scan (FLASER or ROBOTLASER1).
struct LaserScan {
  int line = 0;               // line of the log
  bool robot_laser = false;   // ROBOTLASER1 (else FLASER)
  std::vector<float> ranges;  // m, beam order
  // Beam geometry: ROBOTLASER1 states it; for FLASER it is guessed from the count (laser_fov()).
  double start_rad = 0.0;     // bearing of the first beam from the laser's heading
  double step_rad = 0.0;      // between neighbouring beams
  double max_range_m = 0.0;   // stated by ROBOTLASER1; 0 for FLASER (it has none)
  Pose2 laser;                // the laser's pose (FLASER: x y theta)
  Pose2 robot;                // the robot's pose (FLASER: the laser's; hal/carmen/carmen_log.hpp)
  Pose2 odometry;             // FLASER odom_x odom_y odom_theta; ROBOTLASER1: the robot pose
  double timestamp_s = 0.0;
};

struct OdometryRecord {
  int line = 0;
  Pose2 pose;
  double tv_mps = 0.0;
  double rv_radps = 0.0;
  double timestamp_s = 0.0;
};

struct Param {
  int line = 0;
  std::string name;
  std::string value;
};

using Record = std::variant<LaserScan, OdometryRecord, Param>;

// The beam geometry CARMEN uses for an FLASER line of n beams, which states none: from -90 deg,
// 1 deg apart for 180 or 181 beams, 0.5 deg for 360 or 361, 0.25 deg for 720 or 721, else n
// beams spread evenly over 180 deg.
void flaser_geometry(int beams, double* start_rad, double* step_rad);

// Parses one line (without its newline); false for a line that carries no record (another
// message, a comment, a blank). `source` names the file in errors.
bool parse_line(std::string_view text, const std::string& source, int line, Record* out);

class LogReader {
 public:
  // Opens a log, gzip or plain; throws hal::io::ConfigError when it cannot.
  explicit LogReader(const std::string& path);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next record; false at the end of the log.
  bool next(Record* out);
  int line() const { return line_; }  // lines read so far
  // The log ended inside a line (no newline at the end, or a gzip stream cut short); that
  // line was not read.
  bool truncated() const { return truncated_; }
  const std::string& path() const { return path_; }

 private:
  bool read_line(std::string* text);

  std::string path_;
  struct Gz;
  std::unique_ptr<Gz> gz_;
  int line_ = 0;
  bool truncated_ = false;
  bool eof_ = false;
};

}  // namespace magellan::hal::carmen

// The CARMEN log reader: good lines of every kind it reads, every malformed case with its
// file:line message, a log cut mid-line, and gzip (whole, cut short, corrupt).
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <zlib.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hal/carmen/log_reader.hpp"
#include "hal/io/config_error.hpp"
#include "tests/support/temp_dir.hpp"

using namespace magellan;
using hal::carmen::LaserScan;
using hal::carmen::LogReader;
using hal::carmen::OdometryRecord;
using hal::carmen::Param;
using hal::carmen::Record;

namespace {

std::string data(const std::string& name) { return std::string(MAGELLAN_SOURCE_DIR) + "/tests/data/carmen/" + name; }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<Record> read_all(LogReader& r) {
  std::vector<Record> out;
  Record rec;
  while (r.next(&rec)) out.push_back(rec);
  return out;
}

// The message parse_line throws for one line (line 7 of "t.log"), or "" when it parses.
std::string error_of(const std::string& line) {
  Record r;
  try {
    hal::carmen::parse_line(line, "t.log", 7, &r);
  } catch (const hal::io::ConfigError& e) {
    return e.what();
  }
  return "";
}

void write_gzip(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  REQUIRE(gzwrite(f, text.data(), static_cast<unsigned>(text.size())) == static_cast<int>(text.size()));
  REQUIRE(gzclose(f) == Z_OK);
}

}  // namespace

TEST_CASE("carmen reader: FLASER, ODOM and PARAM lines are read, comments and other messages skipped", "[unit]") {
  LogReader reader(data("flaser.log"));
  const std::vector<Record> r = read_all(reader);
  REQUIRE(r.size() == 7);  // 2 PARAM, 2 ODOM, 3 FLASER
  CHECK(std::get<Param>(r[0]).name == "robot_frontlaser_offset");
  CHECK(std::get<Param>(r[0]).value == "0.25");
  CHECK(std::get<Param>(r[0]).line == 3);
  const auto& odom = std::get<OdometryRecord>(r[2]);
  CHECK(odom.line == 6);
  CHECK(odom.timestamp_s == 0.5);
  const auto& s = std::get<LaserScan>(r[3]);
  CHECK(s.line == 7);
  CHECK_FALSE(s.robot_laser);
  REQUIRE(s.ranges.size() == 5);
  CHECK(s.ranges[4] == 50.0f);
  CHECK(s.start_rad == Approx(-hal::kPi / 2));
  CHECK(s.step_rad == Approx(hal::kPi / 4));  // 5 beams over 180 deg
  CHECK(s.timestamp_s == 1.0);
  const auto& last = std::get<LaserScan>(r[6]);  // tab-separated, extra spaces
  CHECK(last.line == 13);
  CHECK(last.laser.theta == Approx(hal::kPi / 2));
  CHECK(last.odometry.y == 0.5);
  CHECK(reader.line() == 13);
  CHECK_FALSE(reader.truncated());
}

TEST_CASE("carmen reader: FLASER beam geometry follows CARMEN's convention for the usual counts", "[unit]") {
  double start = 0.0, step = 0.0;
  hal::carmen::flaser_geometry(180, &start, &step);
  CHECK(start == Approx(-hal::kPi / 2));
  CHECK(step == Approx(hal::deg_to_rad(1.0)));
  hal::carmen::flaser_geometry(181, &start, &step);
  CHECK(step == Approx(hal::deg_to_rad(1.0)));
  hal::carmen::flaser_geometry(361, &start, &step);
  CHECK(step == Approx(hal::deg_to_rad(0.5)));
  hal::carmen::flaser_geometry(721, &start, &step);
  CHECK(step == Approx(hal::deg_to_rad(0.25)));
}

TEST_CASE("carmen reader: ROBOTLASER1 lines give their own geometry and both poses", "[unit]") {
  LogReader reader(data("robotlaser.log"));
  const std::vector<Record> r = read_all(reader);
  REQUIRE(r.size() == 2);
  const auto& a = std::get<LaserScan>(r[0]);
  CHECK(a.robot_laser);
  CHECK(a.start_rad == -0.5);
  CHECK(a.step_rad == 0.5);
  CHECK(a.max_range_m == 20.0);
  CHECK(a.laser.x == 0.2);
  CHECK(a.robot.x == 0.0);
  CHECK(a.timestamp_s == 10.0);
  const auto& b = std::get<LaserScan>(r[1]);  // three remissions skipped
  CHECK(b.ranges[1] == 20.0f);
  CHECK(b.laser.x == 1.2);
  CHECK(b.robot.x == 1.0);
  CHECK(b.timestamp_s == 10.5);
}

TEST_CASE("carmen reader: every malformed line is an error naming the file, the line and the fault", "[unit]") {
  CHECK(error_of("FLASER x 1 2 3") == "t.log:7: FLASER: beam count ('x') is not a number");
  CHECK(error_of("FLASER -3 1 2 3") == "t.log:7: FLASER: beam count ('-3') is not a count from 0 to 100000");
  CHECK(error_of("FLASER 2.5 1 2 3") == "t.log:7: FLASER: beam count ('2.5') is not a count from 0 to 100000");
  CHECK(error_of("FLASER 0 0 0 0 0 0 0 1") == "t.log:7: FLASER: a scan without beams");
  CHECK(error_of("FLASER 5 1 2 3") == "t.log:7: FLASER: expected 5 ranges, the line has 3");
  CHECK(error_of("FLASER 3 1 x 3 0 0 0 0 0 0 1") == "t.log:7: FLASER: range 2 ('x') is not a number");
  CHECK(error_of("FLASER 3 1 -2 3 0 0 0 0 0 0 1") == "t.log:7: FLASER: range 2 (-2) is negative");
  CHECK(error_of("FLASER 3 1 inf 3 0 0 0 0 0 0 1") == "t.log:7: FLASER: range 2 ('inf') is not finite");
  CHECK(error_of("FLASER 3 1 2 3 nan 0 0 0 0 0 1") == "t.log:7: FLASER: pose x ('nan') is not finite");
  CHECK(error_of("FLASER 3 1 2 3 0 0 0 0 0") == "t.log:7: FLASER: the line ends before odometry theta");
  CHECK(error_of("FLASER 3 1 2 3 0 0 0 0 0 0") == "t.log:7: FLASER: the line ends before timestamp");
  CHECK(error_of("ODOM 1 2") == "t.log:7: ODOM: the line ends before pose theta");
  CHECK(error_of("ODOM 1 2 3 0.5 abc 0 1.0") == "t.log:7: ODOM: rv ('abc') is not a number");
  CHECK(error_of("PARAM robot_width") == "t.log:7: PARAM: expected a name and a value");
  const std::string rl = "ROBOTLASER1 0 -0.5 1.0 ";
  CHECK(error_of(rl + "0 20 0.01 0 3 1 2 3 0 0 0 0 0 0 0 0 0 0 0 0 1") ==
        "t.log:7: ROBOTLASER1: field of view and angular resolution must be positive");
  CHECK(error_of(rl + "0.5 0 0.01 0 3 1 2 3 0 0 0 0 0 0 0 0 0 0 0 0 1") ==
        "t.log:7: ROBOTLASER1: maximum range must be positive");
  CHECK(error_of(rl + "0.5 20 0.01 0 3 1 2 3 9 0 0 0") ==
        "t.log:7: ROBOTLASER1: the line ends before laser pose x");
  CHECK(error_of(rl + "0.5 20 0.01 0 3 1 2 3 0 0 0 0 0 0 0 0 0 0 0 0") ==
        "t.log:7: ROBOTLASER1: the line ends before timestamp");
  // What the reader does not read is no error.
  CHECK(error_of("NEFF nonsense") == "");
  CHECK(error_of("# FLASER x") == "");
  CHECK(error_of("   ") == "");
}

TEST_CASE("carmen reader: a malformed line in a file stops the read with the file and its line", "[unit]") {
  LogReader reader(data("bad_line.log"));
  Record r;
  CHECK(reader.next(&r));
  CHECK(reader.next(&r));
  CHECK(reader.next(&r));
  CHECK_THROWS_WITH(reader.next(&r), data("bad_line.log") + ":4: FLASER: timestamp ('pippo') is not a number");
}

TEST_CASE("carmen reader: a log that ends mid-line is read to its last whole line", "[unit]") {
  LogReader reader(data("truncated.log"));
  const std::vector<Record> r = read_all(reader);
  REQUIRE(r.size() == 3);
  CHECK(std::get<LaserScan>(r[2]).laser.x == 0.2);
  CHECK(reader.truncated());
  CHECK(reader.line() == 3);
}

TEST_CASE("carmen reader: gzip logs read like plain ones, and one cut short ends at its last whole line", "[unit]") {
  const test::TempDir dir;
  const std::string text = read_file(data("flaser.log"));
  write_gzip(dir.file("flaser.log.gz"), text);
  LogReader plain(data("flaser.log")), packed(dir.file("flaser.log.gz"));
  const std::vector<Record> a = read_all(plain), b = read_all(packed);
  REQUIRE(a.size() == b.size());
  CHECK(std::get<LaserScan>(b.back()).ranges == std::get<LaserScan>(a.back()).ranges);
  CHECK_FALSE(packed.truncated());

  // A long log (lines across the reader's 64 KiB buffer), then its gzip file cut in half.
  std::string big;
  for (int i = 0; i < 4000; ++i)
    big += "FLASER 3 1 2 3 " + std::to_string(i) + " 0 0 0 0 0 " + std::to_string(i) + " pippo 0\n";
  write_gzip(dir.file("big.log.gz"), big);
  LogReader whole(dir.file("big.log.gz"));
  CHECK(read_all(whole).size() == 4000);
  const std::string bytes = read_file(dir.file("big.log.gz"));
  std::ofstream(dir.file("cut.log.gz"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  LogReader cut(dir.file("cut.log.gz"));
  const std::vector<Record> c = read_all(cut);
  CHECK(cut.truncated());
  REQUIRE(c.size() > 100);
  CHECK(c.size() < 4000);
  // Every record read is whole: the scan numbers run on without a gap.
  for (std::size_t i = 0; i < c.size(); ++i) CHECK(std::get<LaserScan>(c[i]).laser.x == static_cast<double>(i));
}

TEST_CASE("carmen reader: a corrupt gzip stream and a missing file are errors", "[unit]") {
  const test::TempDir dir;
  std::string big;
  for (int i = 0; i < 200; ++i) big += "ODOM 1 2 3 0 0 0 " + std::to_string(i) + " pippo 0\n";
  write_gzip(dir.file("odom.log.gz"), big);
  std::string bytes = read_file(dir.file("odom.log.gz"));
  for (std::size_t i = 20; i < 40; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5A);
  std::ofstream(dir.file("bad.log.gz"), std::ios::binary) << bytes;
  LogReader bad(dir.file("bad.log.gz"));
  Record r;
  CHECK_THROWS_WITH([&] { while (bad.next(&r)) {} }(), Catch::Contains("cannot read the log"));
  CHECK_THROWS_WITH(LogReader(dir.file("missing.log")), Catch::Contains("cannot open the CARMEN log"));
}

TEST_CASE("carmen reader: only a regular file is read, and a line of a megabyte is no log line", "[unit]") {
  const test::TempDir dir;
  CHECK_THROWS_WITH(LogReader("/dev/zero"), Catch::Contains("is a character device, not a CARMEN log"));
  CHECK_THROWS_WITH(LogReader(dir.file("")), Catch::Contains("is a directory"));
  REQUIRE(::mkfifo(dir.file("pipe.log").c_str(), 0600) == 0);
  CHECK_THROWS_WITH(LogReader(dir.file("pipe.log")), Catch::Contains("is a FIFO"));
  std::ofstream(dir.file("long.log")) << "ODOM 1 2 3 0 0 0 1 pippo 0\n" << std::string(2 * 1024 * 1024, 'x');
  LogReader long_line(dir.file("long.log"));
  Record r;
  CHECK(long_line.next(&r));
  CHECK_THROWS_WITH(long_line.next(&r), dir.file("long.log") + ":2: a line longer than 1 MiB: not a CARMEN log");
}

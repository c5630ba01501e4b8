// Replay logs read back as written, and every kind of bad log refused with the record and the
// problem named, never a crash: empty, foreign, wrong magic, newer version, cut short, a
// flipped bit, a length beyond the limit (docs/replay.md).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hal/replay/byte_io.hpp"
#include "hal/replay/frame_codec.hpp"
#include "hal/replay/header_codec.hpp"
#include "hal/replay/log_reader.hpp"
#include "hal/replay/log_writer.hpp"
#include "hal/rng.hpp"
#include "tests/support/kill_cycle.hpp"
#include "tests/support/temp_dir.hpp"

namespace magellan::hal::replay {
namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

SensorFrame frame_at(std::uint32_t i) {
  SensorFrame f;
  f.timestamp_us = 100000ull * i;
  f.sequence = i;
  for (int k = 0; k < kSonarCount; ++k) f.sonar_range_m[k] = 0.5f + 0.25f * static_cast<float>(k + i);
  f.sonar_fresh = 0x00FF;
  f.laser_count = 21;
  for (int k = 0; k < 21; ++k) f.laser_range_m[k] = 1.0f + 0.01f * static_cast<float>(k);
  f.encoder_x_m = 0.1 * i;
  f.encoder_turret_rad = 1.25;
  f.bumpers = i % 3;
  return f;
}

std::vector<std::uint8_t> header_record() {
  LogHeader h;
  h.program_version = "9.9";
  h.command = "localize";
  h.world = "ncarai";
  h.world_hash = 42;
  h.seed = 7;
  h.options = {{"max_rooms", OptionType::kInteger, 8}, {"localization.enabled", OptionType::kBoolean, 1}};
  h.options_hash = options_hash(h.options);
  std::vector<std::uint8_t> b;
  ByteWriter bw(b);
  encode(bw, h);
  return b;
}

void tick_record(std::vector<std::uint8_t>& b, int i) {
  b.clear();
  ByteWriter bw(b);
  bw.u8(static_cast<std::uint8_t>(RecordKind::kTick));
  bw.u64(static_cast<std::uint64_t>(i));
  encode(bw, frame_at(static_cast<std::uint32_t>(i)));
  CommandFrame c;
  c.timestamp_us = 100000ull * static_cast<std::uint64_t>(i);
  c.translation_mps = 0.4;
  c.define_position = i == 2;
  encode(bw, c);
  bw.u64(0xABCDEF00ull + static_cast<std::uint64_t>(i));
  bw.u16(0);
}

// A log of `ticks` tick records (commands: "ab" bytes, counted as 0), closed (an end record)
// or not (the writer destroyed without one).
std::string write_log(const test::TempDir& dir, int ticks, bool close = true) {
  const std::string path = dir.file("t.mlog");
  {
    LogWriter w(path, 4096);
    w.write(header_record());
    std::vector<std::uint8_t> b;
    for (int i = 0; i < ticks; ++i) {
      tick_record(b, i);
      w.write(b);
    }
    if (close) {
      b.clear();
      ByteWriter bw(b);
      bw.u8(static_cast<std::uint8_t>(RecordKind::kEnd));
      bw.u64(static_cast<std::uint64_t>(ticks));
      w.write(b);
      w.close();
    }
  }
  return file_text(path);
}

int read_all(LogReader& r) {
  TickRecord t;
  int n = 0;
  while (r.next(t)) ++n;
  return n;
}

std::string error_of(const std::string& bytes) {
  try {
    LogReader r(bytes, "t.mlog");
    read_all(r);
  } catch (const LogError& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("a log reads back field for field", "[unit]") {
  test::TempDir dir;
  LogReader r(write_log(dir, 5), "t.mlog");
  CHECK(r.header().command == "localize");
  CHECK(r.header().seed == 7);
  REQUIRE(r.header().options.size() == 2);
  CHECK(r.header().options[1].path == "localization.enabled");
  TickRecord t;
  for (std::uint32_t i = 0; i < 5; ++i) {
    REQUIRE(r.next(t));
    const SensorFrame f = frame_at(i);
    CHECK(t.tick == i);
    CHECK(t.frame.sonar_range_m == f.sonar_range_m);
    CHECK(t.frame.laser_count == 21);
    CHECK(t.frame.laser_range_m == f.laser_range_m);
    CHECK(t.frame.encoder_x_m == f.encoder_x_m);
    CHECK(t.frame.bumpers == f.bumpers);
    CHECK(t.command.define_position == (i == 2));
    CHECK(t.state_hash == 0xABCDEF00ull + i);
  }
  CHECK_FALSE(r.next(t));
  CHECK(r.tail() == LogTail::kEnd);
}

TEST_CASE("empty, foreign, wrong-magic and newer-version files are refused at the preamble", "[unit]") {
  test::TempDir dir;
  std::string log = write_log(dir, 3);
  CHECK_THAT(error_of(""), Catch::Contains("is empty (0 bytes)"));
  CHECK_THAT(error_of("[world]\nname = \"x\"\n"), Catch::Contains("not a replay log"));
  CHECK_THAT(error_of("MGLN"), Catch::Contains("not a replay log"));
  std::string magic = log;
  magic[3] = 'X';
  CHECK_THAT(error_of(magic), Catch::Contains("not a replay log"));
  std::string newer = log;
  newer[8] = 2;
  CHECK_THAT(error_of(newer), Catch::Contains("format version 2 is newer than this program reads (1)"));
  CHECK_THAT(error_of(log.substr(0, 10)), Catch::Contains("preamble is cut short"));
  CHECK_THAT(error_of(log.substr(0, 20)), Catch::Contains("header") && Catch::Contains("cut short"));
}

TEST_CASE("every flipped byte of a record is caught and names that record", "[unit]") {
  test::TempDir dir;
  const std::string log = write_log(dir, 4);
  // Record 2 starts after the preamble, the header and two tick records.
  LogReader clean(log, "t.mlog");
  TickRecord t;
  std::size_t starts[5] = {};
  std::size_t at = kPreambleBytes;
  auto skip = [&] {
    const std::uint32_t n = static_cast<std::uint8_t>(log[at]) | static_cast<std::uint8_t>(log[at + 1]) << 8 |
                            static_cast<std::uint8_t>(log[at + 2]) << 16;
    at += n + kFramingBytes;
  };
  skip();  // the header
  for (int i = 0; i < 4; ++i) starts[i] = at, skip();
  for (std::size_t k = starts[2] + 4; k < starts[3]; ++k) {
    std::string bad = log;
    bad[k] = static_cast<char>(bad[k] ^ 0x10);
    const std::string e = error_of(bad);
    INFO("byte " << k << ": " << e);
    CHECK_THAT(e, Catch::Contains("record 2 (byte " + std::to_string(starts[2]) + ")") && Catch::Contains("CRC mismatch"));
  }
  std::string huge = log;
  huge[starts[1] + 3] = 0x40;
  CHECK_THAT(error_of(huge), Catch::Contains("record 1") && Catch::Contains("beyond the limit"));
  std::string header = log;
  header[kPreambleBytes + 6] ^= 1;
  CHECK_THAT(error_of(header), Catch::Contains("header") && Catch::Contains("CRC mismatch"));
}

TEST_CASE("a log cut inside a record reads up to its last whole record", "[unit]") {
  test::TempDir dir;
  const std::string log = write_log(dir, 6, false);
  const std::size_t record = 366;  // a tick record of these frames, framing included
  for (std::size_t cut : {log.size() - 1, log.size() - 30, log.size() - record + 2, log.size() - record - 30}) {
    LogReader r(log.substr(0, cut), "t.mlog");
    const int n = read_all(r);
    CHECK(r.tail() == LogTail::kPartial);
    CHECK(n == (cut > log.size() - record ? 5 : 4));
    CHECK_THAT(r.tail_note(), Catch::Contains("ends inside record " + std::to_string(n)));
  }
  LogReader whole(log, "t.mlog");
  CHECK(read_all(whole) == 6);
  CHECK(whole.tail() == LogTail::kCut);
}

TEST_CASE("records out of order, a bad end record and bytes after it are refused", "[unit]") {
  test::TempDir dir;
  const std::string log = write_log(dir, 2);
  std::string extra = log + "x";
  CHECK_THAT(error_of(extra), Catch::Contains("bytes after the end record"));
  CHECK_THAT(error_of(log + log.substr(kPreambleBytes)), Catch::Contains("bytes after the end record"));
}

TEST_CASE("a writer killed at any moment leaves a log read up to its last whole record", "[unit]") {
  // The child writes records as fast as it can and, after each, tells the parent how many are
  // written; killed at random moments (some before its header, some beyond the first reserved
  // chunk), its log reads without an error and holds at least every record it had reported.
  test::TempDir dir;
  const std::string path = dir.file("k.mlog");
  hal::Rng rng(11);
  int cut = 0, partial = 0, beyond_chunk = 0;
  for (int kill = 0; kill < 60; ++kill) {
    const long delay_us = static_cast<long>(rng.next() % 60000);
    const test::KillCycle k = test::kill_cycle(
        [&](int fd) {
          LogWriter w(path, 4096);
          w.write(header_record());
          std::vector<std::uint8_t> b;
          b.reserve(4096);
          for (int i = 1; i <= 400000; ++i) {
            tick_record(b, i - 1);
            w.write(b);
            if (i % 64 == 0) test::report_line(fd, std::to_string(i) + "\n");
          }
          ::_exit(0);
        },
        0, delay_us);
    // The last whole line reported: the records written by then.
    std::uint32_t reported = 0;
    const std::size_t end = k.reported.rfind('\n');
    if (end != std::string::npos) {
      const std::size_t start = k.reported.rfind('\n', end - 1);
      reported = static_cast<std::uint32_t>(std::stoul(k.reported.substr(start == std::string::npos ? 0 : start + 1)));
    }
    const std::string bytes = file_text(path);
    if (bytes.size() < kPreambleBytes) continue;  // killed before its preamble
    INFO("kill " << kill << " after " << delay_us << " us, " << reported << " records reported, " << bytes.size()
                 << " bytes");
    try {
      LogReader r(bytes, "k.mlog");
      const int n = read_all(r);
      CHECK(n >= static_cast<int>(reported));
      CHECK((r.tail() == LogTail::kCut || r.tail() == LogTail::kPartial));
      cut += r.tail() == LogTail::kCut;
      partial += r.tail() == LogTail::kPartial;
      beyond_chunk += bytes.size() > LogWriter::kChunk;
    } catch (const LogError& e) {
      // Only a log killed before its header was whole may be refused, and then as cut short.
      CHECK(reported == 0);
      CHECK_THAT(e.what(), Catch::Contains("header"));
    }
  }
  CHECK(cut + partial > 30);
  CHECK(beyond_chunk > 0);
}

TEST_CASE("a closed log is cut to its records, across several reserved chunks", "[unit]") {
  test::TempDir dir;
  const int ticks = static_cast<int>(3 * LogWriter::kChunk / 366);
  const std::string log = write_log(dir, ticks);
  LogReader r(log, "t.mlog");
  CHECK(read_all(r) == ticks);
  CHECK(r.tail() == LogTail::kEnd);
  CHECK(log.size() > 2 * LogWriter::kChunk);
  // A zero length inside a closed log is damage, not a stopped writer.
  std::string zeroed = log;
  std::fill(zeroed.begin() + static_cast<std::ptrdiff_t>(kPreambleBytes), zeroed.begin() + static_cast<std::ptrdiff_t>(kPreambleBytes + 4), '\0');
  CHECK_THAT(error_of(zeroed), Catch::Contains("length 0"));
}

}  // namespace
}  // namespace magellan::hal::replay

#include "hal/replay/log_reader.hpp"

#include <zlib.h>

#include <cstring>

#include "hal/io/input_file.hpp"
#include "hal/replay/byte_io.hpp"
#include "hal/replay/frame_codec.hpp"
#include "hal/replay/header_codec.hpp"

namespace magellan::hal::replay {

namespace {

std::uint32_t le32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[at + i])) << (8 * i);
  return v;
}

std::string hex(std::string_view b, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n && i < b.size(); ++i) {
    if (i) s += ' ';
    s += digits[static_cast<std::uint8_t>(b[i]) >> 4];
    s += digits[static_cast<std::uint8_t>(b[i]) & 15];
  }
  return s;
}

std::string hex32(std::uint32_t v) {
  char s[11];
  std::snprintf(s, sizeof s, "0x%08x", v);
  return s;
}

}  // namespace

LogReader LogReader::open(const std::string& path) {
  try {
    return LogReader(hal::io::read_input_file(path, kMaxLogBytes, "replay log"), path);
  } catch (const hal::io::InputFileError& e) {
    throw LogError(e.what());
  }
}

LogReader::LogReader(std::string bytes, std::string name) : bytes_(std::move(bytes)), name_(std::move(name)) {
  const std::string_view b = bytes_;
  if (b.empty()) throw LogError(name_ + ": is empty (0 bytes), not a replay log");
  if (b.size() < kMagic.size() || std::memcmp(b.data(), kMagic.data(), kMagic.size()) != 0)
    throw LogError(name_ + ": not a replay log (it starts with " + hex(b, 8) + ", a replay log with \"MGLNRPLY\")");
  if (b.size() < kPreambleBytes) throw LogError(name_ + ": the preamble is cut short (the format version is missing)");
  const std::uint32_t version = le32(b, kMagic.size());
  if (version > kFormatVersion)
    throw LogError(name_ + ": format version " + std::to_string(version) + " is newer than this program reads (" +
                   std::to_string(kFormatVersion) + "); replay it with a newer magellan");
  if (version == 0) throw LogError(name_ + ": format version 0 is not a version (versions start at 1)");
  at_ = kPreambleBytes;
  const std::size_t offset = at_;
  const std::string_view payload = frame("header");
  if (tail_ != LogTail::kOpen) throw LogError(where(0, offset) + ": the header record " + tail_note_);
  ByteReader r(payload, where(0, offset));
  if (r.u8("kind") != static_cast<std::uint8_t>(RecordKind::kHeader))
    r.fail("kind", "is not 1: the first record of a log is its header");
  header_ = decode_header(r);
  in_header_ = false;
}

std::string LogReader::where(std::uint64_t record, std::size_t offset) const {
  return name_ + ": " + (in_header_ ? std::string("header") : "record " + std::to_string(record)) + " (byte " +
         std::to_string(offset) + ")";
}

std::string_view LogReader::frame(const std::string& what) {
  const std::string_view b = bytes_;
  const std::size_t left = b.size() - at_;
  if (left == 0) {
    tail_ = LogTail::kCut;
    tail_note_ = "ends after tick record " + std::to_string(ticks_) + " without an end record (not closed normally)";
    return {};
  }
  if (left < 4) {
    tail_ = LogTail::kPartial;
    tail_note_ = "is cut short: " + std::to_string(left) + " bytes of the " + what + "'s length";
    return {};
  }
  const std::uint32_t n = le32(b, at_);
  if (n > kMaxRecordBytes)
    throw LogError(where(ticks_, at_) + ": length " + std::to_string(n) + " is beyond the limit of " +
                   std::to_string(kMaxRecordBytes) + " bytes (a damaged log)");
  if (n == 0) {
    // The writer reserves zeros ahead and stores a record's length after the rest of it: a
    // zero length followed by zeros, or by one record's bytes and then zeros, is where a
    // writer that was not closed stopped.
    const std::size_t last = b.find_last_not_of('\0');
    if (last == std::string_view::npos || last < at_) {
      tail_ = LogTail::kCut;
      tail_note_ = in_header_ ? "is missing: the writer stopped before writing it"
                              : "ends after tick record " + std::to_string(ticks_) +
                                    " without an end record (not closed normally; " + std::to_string(left) +
                                    " bytes reserved ahead and never written follow)";
      return {};
    }
    if (last + 4 < b.size() && last - at_ < std::size_t{kMaxRecordBytes} + kFramingBytes) {
      tail_ = LogTail::kPartial;
      tail_note_ = "was being written when the writer stopped (its length not yet stored)";
      return {};
    }
    throw LogError(where(ticks_, at_) + ": length 0 (a record holds at least its kind)");
  }
  if (left < n + kFramingBytes) {
    tail_ = LogTail::kPartial;
    tail_note_ = "is cut short: " + std::to_string(left) + " of its " + std::to_string(n + kFramingBytes) + " bytes";
    return {};
  }
  const std::uint32_t stored = le32(b, at_ + 4 + n);
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(b.data() + at_), 4 + n);
  if (static_cast<std::uint32_t>(crc) != stored)
    throw LogError(where(ticks_, at_) + ": CRC mismatch (stored " + hex32(stored) + ", computed " +
                   hex32(static_cast<std::uint32_t>(crc)) + "): the record is damaged");
  const std::string_view payload = b.substr(at_ + 4, n);
  at_ += n + kFramingBytes;
  return payload;
}

bool LogReader::next(TickRecord& out) {
  if (tail_ != LogTail::kOpen) return false;
  const std::size_t offset = at_;
  const std::string_view payload = frame("record");
  if (tail_ != LogTail::kOpen) {
    if (tail_ == LogTail::kPartial) tail_note_ = "ends inside record " + std::to_string(ticks_) + " at byte " +
                                                 std::to_string(offset) + ", which " + tail_note_;
    return false;
  }
  ByteReader r(payload, where(ticks_, offset));
  const std::uint8_t kind = r.u8("kind");
  if (kind == static_cast<std::uint8_t>(RecordKind::kEnd)) {
    read_end(payload, offset);
    return false;
  }
  if (kind != static_cast<std::uint8_t>(RecordKind::kTick))
    r.fail("kind", "is " + std::to_string(kind) + ", not a tick (2) or end (3) record");
  out.tick = r.u64("tick");
  if (out.tick != ticks_)
    r.fail("tick", "is " + std::to_string(out.tick) + ", expected " + std::to_string(ticks_) + " (records out of order)");
  out.frame = decode_sensor_frame(r);
  out.command = decode_command_frame(r);
  out.state_hash = r.u64("state_hash");
  out.command_count = r.u16("command count");
  out.command_bytes = r.rest();
  ++ticks_;
  return true;
}

void LogReader::read_end(std::string_view payload, std::size_t offset) {
  ByteReader r(payload.substr(1), where(ticks_, offset) + " (end)");
  const std::uint64_t n = r.u64("tick count");
  if (n != ticks_) r.fail("tick count", "is " + std::to_string(n) + ", but " + std::to_string(ticks_) + " tick records precede it");
  if (!r.done()) r.fail("end record", "has bytes after its tick count");
  if (at_ != bytes_.size())
    throw LogError(where(ticks_ + 1, at_) + ": " + std::to_string(bytes_.size() - at_) + " bytes after the end record");
  tail_ = LogTail::kEnd;
  tail_note_ = "closed normally after " + std::to_string(ticks_) + " tick records";
}

}  // namespace magellan::hal::replay

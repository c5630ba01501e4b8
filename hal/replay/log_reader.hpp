// Reads a replay log (docs/replay.md): the preamble and header at once, then one tick record
// per next(). Every fault -- not a log, a newer version, a record cut short, a CRC mismatch, a
// field out of range -- throws LogError naming the file, the record and its byte offset. A log
// whose writer was killed ends inside a record: that is not an error, the records before it
// read normally and tail() says so.
#pragma once

#include <cstdint>
#include <string>

#include "hal/replay/log_format.hpp"

namespace magellan::hal::replay {

enum class LogTail : std::uint8_t {
  kOpen,     // records remain
  kEnd,      // the end record: the writer closed normally
  kCut,      // the bytes end after a whole record, without an end record
  kPartial,  // the bytes end inside a record (the writer was killed while writing it)
};

class LogReader {
 public:
  // The whole file (a regular file, at most kMaxLogBytes); throws LogError.
  static LogReader open(const std::string& path);
  // A log held in memory; `name` stands for the file in messages.
  LogReader(std::string bytes, std::string name);

  const LogHeader& header() const { return header_; }
  // The next tick record (its command bytes point into this reader); false at the end.
  bool next(TickRecord& out);
  LogTail tail() const { return tail_; }
  std::uint64_t ticks_read() const { return ticks_; }
  // Where and how the log ended, for a note: "ends inside record 12 at byte 3456 (...)".
  const std::string& tail_note() const { return tail_note_; }
  const std::string& name() const { return name_; }

 private:
  // The next framed payload (its CRC checked), or an empty view at the end of the bytes (tail_ set).
  std::string_view frame(const std::string& what);
  std::string where(std::uint64_t record, std::size_t offset) const;
  void read_end(std::string_view payload, std::size_t offset);

  std::string bytes_;
  std::string name_;
  std::size_t at_ = 0;
  LogHeader header_;
  std::uint64_t ticks_ = 0;
  bool in_header_ = true;  // messages name the header until it is read
  LogTail tail_ = LogTail::kOpen;
  std::string tail_note_;
};

}  // namespace magellan::hal::replay

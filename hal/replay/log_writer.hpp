// Writes a replay log's records (docs/replay.md): the preamble when opened, then each payload
// framed by its length and CRC-32 and handed to the operating system at once (fflush), so a
// writer killed at any moment leaves every record before the current one whole. Memory for
// the largest record is reserved when the writer is made; writing allocates nothing.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace magellan::hal::replay {

class LogWriter {
 public:
  // Creates (or truncates) path and writes the preamble; max_payload_bytes sizes the stdio
  // buffer so a record leaves in one write. Throws std::runtime_error naming the file.
  LogWriter(const std::string& path, std::size_t max_payload_bytes);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // One record: length, payload, CRC; flushed. Throws std::runtime_error when it cannot be
  // written (a full disk), or when the payload is beyond the format's limit.
  void write(std::span<const std::uint8_t> payload);
  // Flushes and closes; throws when the close fails. The destructor closes quietly.
  void close();
  const std::string& path() const { return path_; }

 private:
  void put(const void* p, std::size_t n);
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
};

}  // namespace magellan::hal::replay

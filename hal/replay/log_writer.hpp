// Writes a replay log's records (docs/replay.md): the preamble when opened, then each payload
// framed by its length and CRC-32.
//
// A regular file is written through a shared memory mapping of space reserved ahead
// (posix_fallocate, a chunk at a time): a record is copied into the operating system's page
// cache with no system call, so that recording costs a tick a copy rather than a `write`. A
// record's length is stored after its payload and CRC, and the reserved space after the last
// record is zeros: a writer killed at any moment leaves a file the reader recognises as
// stopped -- every record before the current one whole, then zeros, or the current record's
// bytes behind a zero length, then zeros -- and close() cuts the file to what was written.
// Anything else (a pipe, a terminal) gets one `writev` a record. Memory is reserved when the
// writer is made; writing allocates nothing on the heap.
#pragma once

#include <sys/uio.h>

#include <cstdint>
#include <span>
#include <string>

namespace magellan::hal::replay {

class LogWriter {
 public:
  // Creates (or truncates) path and writes the preamble; the first reservation holds at
  // least a record of max_payload_bytes. Throws std::runtime_error naming the file.
  LogWriter(const std::string& path, std::size_t max_payload_bytes);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // One record: length, payload, CRC. Throws std::runtime_error when it cannot be written (a
  // full disk: the space is reserved before anything is copied), or when the payload is
  // beyond the format's limit.
  void write(std::span<const std::uint8_t> payload);
  // Cuts the file to the records written and closes it; throws when that fails. The
  // destructor closes quietly.
  void close();
  const std::string& path() const { return path_; }
  // Bytes of the log written so far (preamble and framed records).
  std::size_t size() const { return at_; }

  // The reservation grows by this much at least (and doubles up to kMaxChunk).
  static constexpr std::size_t kChunk = std::size_t{4} << 20;
  static constexpr std::size_t kMaxChunk = std::size_t{64} << 20;

 private:
  void reserve(std::size_t bytes);
  void write_all(iovec* parts, int count);
  // Unmaps, cuts the file to what was written and closes it: the first error's errno, or 0.
  int release() noexcept;
  [[noreturn]] void fail(const std::string& what, int err) const;
  std::string path_;
  int fd_ = -1;
  bool mapped_file_ = false;    // a regular file, written through the mapping
  std::uint8_t* map_ = nullptr;
  std::size_t reserved_ = 0;    // bytes of the file reserved and mapped
  std::size_t at_ = 0;          // bytes written
};

}  // namespace magellan::hal::replay

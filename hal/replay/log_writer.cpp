#include "hal/replay/log_writer.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>
#include <zlib.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "hal/replay/log_format.hpp"

namespace magellan::hal::replay {

namespace {
void le32(std::uint32_t v, std::uint8_t out[4]) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
}  // namespace

LogWriter::LogWriter(const std::string& path, std::size_t max_payload_bytes) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create the replay log: " + std::strerror(errno));
  struct stat st {};
  mapped_file_ = ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode);
  std::uint8_t preamble[kPreambleBytes];
  std::memcpy(preamble, kMagic.data(), kMagic.size());
  le32(kFormatVersion, preamble + kMagic.size());
  try {
    // The preamble goes first, so that a writer stopped at once leaves a file that says what
    // it is; the reservation follows it.
    const bool mapped = mapped_file_;
    mapped_file_ = false;
    put(0, preamble, kPreambleBytes);
    mapped_file_ = mapped;
    if (mapped_file_) reserve(kPreambleBytes + max_payload_bytes + kFramingBytes + 4);
  } catch (...) {
    if (map_) ::munmap(map_, reserved_);
    ::close(fd_);
    throw;
  }
  at_ = kPreambleBytes;
}

LogWriter::~LogWriter() {
  if (fd_ < 0) return;
  if (map_) ::munmap(map_, reserved_);
  if (mapped_file_) (void)::ftruncate(fd_, static_cast<off_t>(at_));
  ::close(fd_);
}

void LogWriter::fail(const std::string& what, int err) const {
  throw std::runtime_error(path_ + ": " + what + ": " + std::strerror(err));
}

// Reserves the file's blocks to `bytes` (so that a full disk is an error here, not a SIGBUS
// when the mapping is written) and maps them.
void LogWriter::reserve(std::size_t bytes) {
  if (bytes <= reserved_) return;
  const std::size_t step = std::min(std::max(reserved_, kChunk), kMaxChunk);
  std::size_t size = reserved_ + step;
  while (size < bytes) size += step;
  if (const int err = ::posix_fallocate(fd_, 0, static_cast<off_t>(size)); err != 0)
    fail("cannot reserve " + std::to_string(size) + " bytes for the replay log", err);
  void* m = map_ ? ::mremap(map_, reserved_, size, MREMAP_MAYMOVE)
                 : ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
  if (m == MAP_FAILED) fail("cannot map the replay log", errno);
  map_ = static_cast<std::uint8_t*>(m);
  reserved_ = size;
}

// Copies into the mapping, or writes at the end of a file that is not mapped.
void LogWriter::put(std::size_t offset, const void* p, std::size_t n) {
  if (mapped_file_) {
    std::memcpy(map_ + offset, p, n);
    return;
  }
  const auto* b = static_cast<const std::uint8_t*>(p);
  while (n > 0) {
    const ssize_t k = ::write(fd_, b, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail("cannot write the replay log", k < 0 ? errno : EIO);
    b += k;
    n -= static_cast<std::size_t>(k);
  }
}

void LogWriter::write(std::span<const std::uint8_t> payload) {
  if (fd_ < 0) throw std::logic_error(path_ + ": the replay log is closed");
  if (payload.size() > kMaxRecordBytes)
    throw std::runtime_error(path_ + ": a record of " + std::to_string(payload.size()) +
                             " bytes is beyond the replay log's limit of " + std::to_string(kMaxRecordBytes));
  const std::size_t n = payload.size();
  std::uint8_t length[4], crc_bytes[4];
  le32(static_cast<std::uint32_t>(n), length);
  uLong crc = crc32(0L, length, 4);
  crc = crc32(crc, payload.data(), static_cast<uInt>(n));
  le32(static_cast<std::uint32_t>(crc), crc_bytes);
  if (!mapped_file_) {
    // One system call a record (more only when the system takes part of it).
    iovec parts[3] = {{length, 4}, {const_cast<std::uint8_t*>(payload.data()), n}, {crc_bytes, 4}};
    int first = 0;
    while (first < 3) {
      const ssize_t k = ::writev(fd_, parts + first, 3 - first);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) fail("cannot write the replay log", k < 0 ? errno : EIO);
      auto done = static_cast<std::size_t>(k);
      while (first < 3 && done >= parts[first].iov_len) done -= parts[first++].iov_len;
      if (first < 3) {
        parts[first].iov_base = static_cast<std::uint8_t*>(parts[first].iov_base) + done;
        parts[first].iov_len -= done;
      }
    }
    at_ += n + kFramingBytes;
    return;
  }
  // The record and a zero length after it (where the next record's goes) must fit.
  reserve(at_ + n + kFramingBytes + 4);
  put(at_ + 4, payload.data(), n);
  put(at_ + 4 + n, crc_bytes, 4);
  // The length last: until it is stored, a reader sees a zero length, the writer stopped here.
  std::atomic_signal_fence(std::memory_order_seq_cst);
  put(at_, length, 4);
  at_ += n + kFramingBytes;
}

void LogWriter::close() {
  if (fd_ < 0) return;
  int err = 0;
  if (map_ && ::munmap(map_, reserved_) != 0) err = errno;
  map_ = nullptr;
  if (mapped_file_ && ::ftruncate(fd_, static_cast<off_t>(at_)) != 0 && err == 0) err = errno;
  if (::close(fd_) != 0 && err == 0) err = errno;
  fd_ = -1;
  if (err != 0) fail("cannot write the replay log", err);
}

}  // namespace magellan::hal::replay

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
  const bool regular = ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode);
  std::uint8_t preamble[kPreambleBytes];
  std::memcpy(preamble, kMagic.data(), kMagic.size());
  le32(kFormatVersion, preamble + kMagic.size());
  try {
    // The preamble goes first, so that a writer stopped at once leaves a file that says what
    // it is; the reservation follows it.
    iovec part{preamble, kPreambleBytes};
    write_all(&part, 1);
    at_ = kPreambleBytes;
    if (regular) {
      mapped_file_ = true;
      reserve(kPreambleBytes + max_payload_bytes + kFramingBytes + 4);
    }
  } catch (...) {
    release();
    throw;
  }
}

LogWriter::~LogWriter() { release(); }

int LogWriter::release() noexcept {
  if (fd_ < 0) return 0;
  int err = 0;
  if (map_ && ::munmap(map_, reserved_) != 0) err = errno;
  map_ = nullptr;
  if (mapped_file_ && ::ftruncate(fd_, static_cast<off_t>(at_)) != 0 && err == 0) err = errno;
  if (::close(fd_) != 0 && err == 0) err = errno;
  fd_ = -1;
  return err;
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

// Writes the parts at the end of the file: one system call, more only when the system takes
// part of it.
void LogWriter::write_all(iovec* parts, int count) {
  int first = 0;
  while (first < count) {
    const ssize_t k = ::writev(fd_, parts + first, count - first);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail("cannot write the replay log", k < 0 ? errno : EIO);
    auto done = static_cast<std::size_t>(k);
    while (first < count && done >= parts[first].iov_len) done -= parts[first++].iov_len;
    if (first < count) {
      parts[first].iov_base = static_cast<std::uint8_t*>(parts[first].iov_base) + done;
      parts[first].iov_len -= done;
    }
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
  if (mapped_file_) {
    // The record and a zero length after it (where the next record's goes) must fit; the
    // length is stored last: until then a reader sees a zero length, the writer stopped here.
    reserve(at_ + n + kFramingBytes + 4);
    std::memcpy(map_ + at_ + 4, payload.data(), n);
    std::memcpy(map_ + at_ + 4 + n, crc_bytes, 4);
    std::atomic_signal_fence(std::memory_order_seq_cst);
    std::memcpy(map_ + at_, length, 4);
  } else {
    iovec parts[3] = {{length, 4}, {const_cast<std::uint8_t*>(payload.data()), n}, {crc_bytes, 4}};
    write_all(parts, 3);
  }
  at_ += n + kFramingBytes;
}

void LogWriter::close() {
  if (const int err = release(); err != 0) fail("cannot write the replay log", err);
}

}  // namespace magellan::hal::replay

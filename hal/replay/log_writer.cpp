#include "hal/replay/log_writer.hpp"

#include <zlib.h>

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

LogWriter::LogWriter(const std::string& path, std::size_t max_payload_bytes)
    : path_(path), buffer_(max_payload_bytes + kFramingBytes + kPreambleBytes) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error(path + ": cannot create the replay log: " + std::strerror(errno));
  std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size());
  std::uint8_t version[4];
  le32(kFormatVersion, version);
  put(kMagic.data(), kMagic.size());
  put(version, 4);
  if (std::fflush(file_) != 0) throw std::runtime_error(path_ + ": cannot write the replay log: " + std::strerror(errno));
}

LogWriter::~LogWriter() {
  if (file_) std::fclose(file_);
}

void LogWriter::put(const void* p, std::size_t n) {
  if (std::fwrite(p, 1, n, file_) != n)
    throw std::runtime_error(path_ + ": cannot write the replay log: " + std::strerror(errno));
}

void LogWriter::write(std::span<const std::uint8_t> payload) {
  if (!file_) throw std::logic_error(path_ + ": the replay log is closed");
  if (payload.size() > kMaxRecordBytes)
    throw std::runtime_error(path_ + ": a record of " + std::to_string(payload.size()) +
                             " bytes is beyond the replay log's limit of " + std::to_string(kMaxRecordBytes));
  std::uint8_t length[4], crc_bytes[4];
  le32(static_cast<std::uint32_t>(payload.size()), length);
  uLong crc = crc32(0L, length, 4);
  crc = crc32(crc, payload.data(), static_cast<uInt>(payload.size()));
  le32(static_cast<std::uint32_t>(crc), crc_bytes);
  put(length, 4);
  put(payload.data(), payload.size());
  put(crc_bytes, 4);
  if (std::fflush(file_) != 0) throw std::runtime_error(path_ + ": cannot write the replay log: " + std::strerror(errno));
}

void LogWriter::close() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0;
  const int err = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw std::runtime_error(path_ + ": cannot write the replay log: " + std::strerror(err));
}

}  // namespace magellan::hal::replay

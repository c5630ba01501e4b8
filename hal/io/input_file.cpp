#include "hal/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>


namespace magellan::hal::io {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor however the read ends.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string byte_size(std::uint64_t bytes) {
  char buf[48];
  if (bytes >= kMiB)
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / static_cast<double>(kMiB));
  else if (bytes >= 1024)
    std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(bytes) / 1024.0);
  else
    std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
  std::string s = buf;
  // "64.0 KiB" reads better as "64 KiB".
  if (const auto dot = s.find(".0 "); dot != std::string::npos) s.erase(dot, 2);
  return s;
}

namespace {

// Opens path for reading and refuses what is not a regular file of at most max_bytes.
Fd open_input(const std::string& path, std::uint64_t max_bytes, const std::string& name, std::uint64_t* size) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer before fstat can refuse it.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) throw InputFileError(path, "cannot open the " + name + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw InputFileError(path, "cannot read the " + name + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw InputFileError(path, std::string("is ") + kind_of(st.st_mode) + ", not a " + name +
                                   "; only regular files are read");
  *size = static_cast<std::uint64_t>(st.st_size);
  if (*size > max_bytes)
    throw InputFileError(path, "is " + byte_size(*size) + "; a " + name + " may be at most " +
                                   byte_size(max_bytes));
  return Fd{std::exchange(f.fd, -1)};
}

}  // namespace

int open_input_file(const std::string& path, std::uint64_t max_bytes, std::string_view what) {
  std::uint64_t size = 0;
  Fd f = open_input(path, max_bytes, std::string(what), &size);
  return std::exchange(f.fd, -1);
}

std::string read_input_file(const std::string& path, std::uint64_t max_bytes, std::string_view what) {
  std::uint64_t size = 0;
  const std::string name(what);
  const Fd f = open_input(path, max_bytes, name, &size);
  std::string text(size, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(f.fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputFileError(path, "cannot read the " + name + ": " + std::strerror(errno));
    if (n == 0) break;  // shrank while being read: what is there is all there is
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

}  // namespace magellan::hal::io

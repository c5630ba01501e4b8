// Reading an input file whole, with the limits every reader shares: only a regular file is
// read (a FIFO would block for ever, a device such as /dev/zero never ends, a directory is a
// slip of the path), and only up to a stated size, so a wrong path can never exhaust memory.
// The limits are listed in docs/limits.md.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "hal/io/config_error.hpp"

namespace magellan::hal::io {

// The file could not be read at all (missing, not a regular file, too large): the fault is
// where the path was written, which a caller may report instead (a world's [floor_plan]).
class InputFileError : public ConfigError {
 public:
  InputFileError(const std::string& file, const std::string& what) : ConfigError(file, 0, what) {}
};

inline constexpr std::uint64_t kMiB = 1024 * 1024;
// A world file: the built-in ones are about 20 KiB; a floor plan holds the big walls.
inline constexpr std::uint64_t kMaxWorldFileBytes = 16 * kMiB;
// A robot configuration: about 2 KiB.
inline constexpr std::uint64_t kMaxRobotConfigBytes = 1 * kMiB;
// A map_server YAML: a handful of `key: value` lines.
inline constexpr std::uint64_t kMaxMapYamlBytes = 64 * 1024;
// A PGM image: an 8-bit image at the 16,384-pixel side limit, with room for its header.
inline constexpr std::uint64_t kMaxPgmBytes = 16384ull * 16384ull + 64 * 1024;

// A CARMEN laser log, gzip or plain: the public logs are well under 100 MiB.
inline constexpr std::uint64_t kMaxCarmenLogBytes = 1024 * kMiB;
// A line of a CARMEN log: a 1081-beam scan is about 10 KiB.
inline constexpr std::uint64_t kMaxCarmenLineBytes = 1 * kMiB;

// For readers that stream a file: the file opened for reading, a descriptor the caller owns,
// after the checks read_input_file makes (InputFileError when path cannot be opened, is not a
// regular file or is larger than max_bytes). Reading through it reads the file checked.
int open_input_file(const std::string& path, std::uint64_t max_bytes, std::string_view what);

// The whole file at path. Throws InputFileError naming the file when it cannot be opened, is
// not a regular file, or is larger than max_bytes; `what` names it in the
// message ("world file", "floor plan image").
std::string read_input_file(const std::string& path, std::uint64_t max_bytes, std::string_view what);

// "12.5 MiB", "64 KiB", "300 bytes": a size for messages.
std::string byte_size(std::uint64_t bytes);

}  // namespace magellan::hal::io

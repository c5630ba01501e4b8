// The replay log's constants and the plain data of its records (docs/replay.md, version 1).
// The HAL reads and writes the framing, the header and the frames; operator commands are
// controller messages, so a tick record carries them as bytes the host encodes
// (host/replay/command_codec.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hal/frames.hpp"

namespace magellan::hal::replay {

inline constexpr std::array<char, 8> kMagic = {'M', 'G', 'L', 'N', 'R', 'P', 'L', 'Y'};
inline constexpr std::uint32_t kFormatVersion = 1;
inline constexpr std::size_t kPreambleBytes = 12;                // magic + version
inline constexpr std::uint32_t kMaxRecordBytes = 1024 * 1024;   // a payload's limit
inline constexpr std::size_t kFramingBytes = 8;                  // length + CRC
// A log file's limit when read (about 30 simulated hours at 10 Hz with a 361-ray laser).
inline constexpr std::uint64_t kMaxLogBytes = 4ull * 1024 * 1024 * 1024;

enum class RecordKind : std::uint8_t { kHeader = 1, kTick = 2, kEnd = 3 };

enum class OptionType : std::uint8_t { kInteger = 0, kReal = 1, kBoolean = 2 };

// One controller option by its full path; value holds the i64, the f64's bits or 0/1.
struct OptionEntry {
  std::string path;
  OptionType type = OptionType::kInteger;
  std::uint64_t value = 0;
  bool operator==(const OptionEntry&) const = default;
};

struct LogHeader {
  std::string program_version;
  std::string command;   // the subcommand recorded
  std::string world;     // as given
  std::uint64_t world_hash = 0;
  std::uint64_t seed = 0;
  std::uint64_t options_hash = 0;  // of the option table as encoded (options_hash())
  std::uint64_t map_hash = 0;      // the loaded map's state hash; 0: none loaded
  std::string map_database;        // "" when none
  std::vector<OptionEntry> options;
};

// One tick as recorded. command_bytes points into the reader's buffer: `command_count`
// commands encoded back to back.
struct TickRecord {
  std::uint64_t tick = 0;
  SensorFrame frame;
  CommandFrame command;
  std::uint64_t state_hash = 0;
  std::uint16_t command_count = 0;
  std::string_view command_bytes;
};

}  // namespace magellan::hal::replay

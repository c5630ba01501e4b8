// Replays a log (docs/replay.md): a controller rebuilt from the recorded options (and the map
// database when the run loaded one) is fed the recorded frames and operator commands through
// the run loop, and every command frame and state hash it produces is compared with the
// recorded ones. The first difference stops the replay and is reported.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"
#include "hal/replay/log_reader.hpp"

namespace magellan::host::replay {

struct ReplayOptions {
  std::string db;  // the map database ("": the one the log names, when it loaded one)
  std::uint64_t until_tick = std::numeric_limits<std::uint64_t>::max();  // stop after this tick
  std::vector<std::string> set;  // "path=value" controller options changed before the run
  // Called after the tick `dump_tick` with the controller (--dump).
  std::optional<std::uint64_t> dump_tick;
  std::function<void(const controller::core::Controller&)> on_dump;
};

// The first field that differs, with both values as text.
struct Divergence {
  std::uint64_t tick = 0;
  std::string field;
  std::string recorded;
  std::string replayed;
};

struct ReplayResult {
  hal::replay::LogHeader header;
  std::uint64_t ticks_matched = 0;
  std::optional<Divergence> divergence;
  bool stopped_early = false;        // at until_tick
  std::string options_note;          // how the rebuilt options differ from the recorded ones ("" same)
  hal::replay::LogTail tail = hal::replay::LogTail::kOpen;
  std::string tail_note;
  std::uint64_t last_state_hash = 0;  // after the last tick replayed
  std::uint64_t commands = 0;         // operator commands fed
};

// Throws hal::replay::LogError for a log that cannot be read, std::runtime_error for a map
// database that is not the recorded one or cannot be loaded.
ReplayResult replay(const std::string& log_path, const ReplayOptions& options);

// 0x and 16 hex digits.
std::string hex(std::uint64_t v);

// The controller's snapshot as text, one `name: value` line each (--dump).
std::string describe(const controller::core::Controller& controller);

}  // namespace magellan::host::replay

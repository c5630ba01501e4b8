// Operator commands (controller/core/messages.hpp) as a replay log's tick records hold them
// (docs/replay.md: id, type, then the body field by field).
#pragma once

#include "controller/core/messages.hpp"
#include "hal/replay/byte_io.hpp"

namespace magellan::host::replay {

// The most bytes one command takes (a SetRoomTransform or AddLink with two full names).
inline constexpr std::size_t kMaxCommandBytes = 128;

void encode(hal::replay::ByteWriter& w, const controller::core::Command& c);
// Throws hal::replay::LogError (through the reader) on a field cut short or out of range.
controller::core::Command decode_command(hal::replay::ByteReader& r);

}  // namespace magellan::host::replay

// The sensor and command frames as the replay log holds them (docs/replay.md, tick payload).
#pragma once

#include "hal/frames.hpp"
#include "hal/replay/byte_io.hpp"

namespace magellan::hal::replay {

void encode(ByteWriter& w, const SensorFrame& f);
void encode(ByteWriter& w, const CommandFrame& c);
// Throw LogError (through the reader) on a field cut short or out of range.
SensorFrame decode_sensor_frame(ByteReader& r);
CommandFrame decode_command_frame(ByteReader& r);

}  // namespace magellan::hal::replay

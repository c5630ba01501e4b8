// The header record's payload (docs/replay.md) and the options hash over its option table.
#pragma once

#include <cstdint>
#include <vector>

#include "hal/replay/byte_io.hpp"
#include "hal/replay/log_format.hpp"

namespace magellan::hal::replay {

void encode(ByteWriter& w, const LogHeader& h);  // kind byte included
// The payload after its kind byte; throws LogError on a field cut short or out of range.
LogHeader decode_header(ByteReader& r);
// FNV-1a 64 over the option table as encoded (its count, then each entry).
std::uint64_t options_hash(const std::vector<OptionEntry>& options);

}  // namespace magellan::hal::replay

// Any bytes as a replay log: read the header, every record and every command in it. A bad
// log must end in hal::replay::LogError, never in a crash or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/replay/byte_io.hpp"
#include "hal/replay/log_reader.hpp"
#include "host/replay/command_codec.hpp"
#include "host/replay/option_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace magellan;
  try {
    hal::replay::LogReader r(std::string(reinterpret_cast<const char*>(data), size), "fuzz.mlog");
    try {
      (void)host::replay::options_from(r.header().options);
    } catch (const std::runtime_error&) {
    }
    hal::replay::TickRecord t;
    while (r.next(t)) {
      hal::replay::ByteReader b(t.command_bytes, "commands");
      for (std::uint16_t i = 0; i < t.command_count; ++i) (void)host::replay::decode_command(b);
    }
  } catch (const hal::replay::LogError&) {
  }
  return 0;
}

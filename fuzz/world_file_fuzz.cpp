// Any bytes as a world file (TOML): parsed and checked as load_world does, a fault ending in
// hal::io::ConfigError (file:line), never a crash. A floor plan it names is looked for in a
// folder that does not exist.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/io/config_error.hpp"
#include "hal/sim/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace magellan;
  try {
    (void)hal::sim::parse_world(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml",
                                "/nonexistent-fuzz-folder");
  } catch (const hal::io::ConfigError&) {
  }
  return 0;
}

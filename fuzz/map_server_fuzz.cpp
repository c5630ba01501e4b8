// Any bytes as a map_server YAML and as a PGM image (the first byte chooses), the occupied
// cells of a PGM taken with the default YAML: a fault ends in hal::io::ConfigError, never in
// a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/io/config_error.hpp"
#include "hal/io/map_server.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace magellan;
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] & 1) {
      (void)hal::io::parse_map_yaml(text, "fuzz.yaml");
    } else {
      const hal::io::PgmImage image = hal::io::parse_pgm(text, "fuzz.pgm");
      (void)hal::io::occupied_cells(image, hal::io::MapYaml{});
    }
  } catch (const hal::io::ConfigError&) {
  }
  return 0;
}

#include "host/sim/world_hash.hpp"

#include "hal/io/embedded_files.hpp"
#include "hal/io/input_file.hpp"
#include "hal/rng.hpp"
#include "hal/sim/world.hpp"

namespace magellan::host::sim {

std::uint64_t world_hash(const std::string& path_or_name) {
  std::string text;
  if (hal::sim::names_builtin_world(path_or_name)) {
    const auto embedded = hal::io::find_embedded("assets/worlds/" + path_or_name + ".toml");
    if (embedded) text = std::string(*embedded);
  } else {
    text = hal::io::read_input_file(path_or_name, hal::io::kMaxWorldFileBytes, "world file");
  }
  hal::Fnv1a h;
  h.add_bytes(text.data(), text.size());
  return h.value();
}

}  // namespace magellan::host::sim

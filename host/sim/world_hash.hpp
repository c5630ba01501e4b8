// The content hash of a world file (FNV-1a 64 over its bytes), for a replay log's header: a
// built-in world's embedded text, or the file a path names. A floor plan it names is not
// included.
#pragma once

#include <cstdint>
#include <string>

namespace magellan::host::sim {

// Throws as load_world does when the world cannot be read.
std::uint64_t world_hash(const std::string& path_or_name);

}  // namespace magellan::host::sim

// Asset files compiled into the programs, so the built-in worlds and robot configuration are
// there without a checkout (cmake/embed.cmake generates the table).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace magellan::hal::io {

struct EmbeddedFile {
  std::string_view path;      // relative to the repository root, e.g. "assets/worlds/ncarai.toml"
  std::string_view contents;
};

std::span<const EmbeddedFile> embedded_assets();

// The contents of an embedded asset by its relative path.
inline std::optional<std::string_view> find_embedded(std::string_view path) {
  for (const auto& f : embedded_assets())
    if (f.path == path) return f.contents;
  return std::nullopt;
}

}  // namespace magellan::hal::io

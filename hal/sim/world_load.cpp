// Loading a world by name or path: the built-in worlds compiled into the programs, or a world
// file read as an input file (hal/io/input_file.hpp: regular files only, at most 16 MiB).
#include <algorithm>
#include <filesystem>

#include "hal/io/config_error.hpp"
#include "hal/io/embedded_files.hpp"
#include "hal/io/input_file.hpp"
#include "hal/sim/world.hpp"

namespace magellan::hal::sim {

using hal::io::ConfigError;

namespace {
constexpr const char* kBuiltinPrefix = "assets/worlds/";
}  // namespace

bool names_builtin_world(const std::string& path_or_name) {
  return path_or_name.find('/') == std::string::npos &&
         !(path_or_name.size() >= 5 && path_or_name.compare(path_or_name.size() - 5, 5, ".toml") == 0);
}

World load_world(const std::string& path_or_name) {
  if (names_builtin_world(path_or_name)) {
    const std::string asset = kBuiltinPrefix + path_or_name + ".toml";
    const auto text = hal::io::find_embedded(asset);
    if (!text) {
      std::string names;
      for (const auto& n : builtin_world_names()) names += (names.empty() ? "" : ", ") + n;
      throw ConfigError(path_or_name, 0,
                        "no built-in world of that name (built-in worlds: " + names +
                            "); to load a file give a path ending in .toml or containing '/'");
    }
    return parse_world(*text, asset, kBuiltinPrefix);
  }
  const std::string text = hal::io::read_input_file(path_or_name, hal::io::kMaxWorldFileBytes, "world file");
  std::string dir = std::filesystem::path(path_or_name).parent_path().string();
  return parse_world(text, path_or_name, dir.empty() ? "." : dir);
}

std::vector<std::string> builtin_world_names() {
  std::vector<std::string> names;
  const std::string_view prefix = kBuiltinPrefix, suffix = ".toml";
  for (const auto& f : hal::io::embedded_assets()) {
    const std::string_view p = f.path;
    if (p.size() > prefix.size() + suffix.size() && p.substr(0, prefix.size()) == prefix &&
        p.substr(p.size() - suffix.size()) == suffix) {
      const std::string_view name = p.substr(prefix.size(), p.size() - prefix.size() - suffix.size());
      if (name.find('/') == std::string_view::npos) names.emplace_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace magellan::hal::sim

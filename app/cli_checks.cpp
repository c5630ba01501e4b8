#include "app/cli_checks.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "hal/io/text_format.hpp"
#include "hal/sim/world.hpp"
#include "host/map_database.hpp"

namespace magellan::app {

namespace {

namespace fs = std::filesystem;
using hal::io::short_number;

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// The file at path as the system identifies it; false when there is none.
bool identity(const std::string& path, struct stat& st) { return ::stat(path.c_str(), &st) == 0; }

// The absolute, normalised path, for files that do not exist yet.
std::string absolute_name(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? path : p.string();
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  const bool ea = identity(a, sa), eb = identity(b, sb);
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  return absolute_name(a) == absolute_name(b);
}

std::string folder_of(const std::string& path) {
  const fs::path folder = fs::path(path).parent_path();
  return folder.empty() ? std::string(".") : folder.string();
}

}  // namespace

std::string unwritable(const FileUse& out) {
  struct stat st {};
  const std::string folder = folder_of(out.path);
  if (identity(out.path, st)) {
    if (S_ISDIR(st.st_mode)) return "is a directory";
    if (::access(out.path.c_str(), W_OK) != 0) return "cannot be written (no write permission)";
    if (!out.database) return {};
  } else if (errno != ENOENT) {
    return "cannot be reached (" + std::string(std::strerror(errno)) + ")";
  }
  struct stat fst {};
  if (!identity(folder, fst)) return "cannot be created: the folder '" + folder + "' does not exist";
  if (!S_ISDIR(fst.st_mode)) return "cannot be created: '" + folder + "' is not a folder";
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return out.database ? "cannot be written: the folder '" + folder + "' is not writable (a database "
                          "needs its -wal and -shm files beside it)"
                        : "cannot be created: the folder '" + folder + "' is not writable";
  return {};
}

CLI::Validator finite_in(double lo, double hi) {
  const std::string range = short_number(lo) + " to " + short_number(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(trimmed(text), v)) return "'" + text + "' is not a number";
        if (std::isnan(v)) return "'" + text + "' is not a number (NaN); expected " + range;
        if (!std::isfinite(v)) return "'" + text + "' is infinite; expected " + range;
        if (v < lo || v > hi) return short_number(v) + " is out of range; expected " + range;
        return {};
      },
      "NUMBER in [" + range + "]");
}

CLI::Validator seed_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string t = trimmed(text);
        std::uint64_t v = 0;
        const bool digits = !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || !CLI::detail::lexical_cast(t, v))
          return "'" + text + "' is not a seed; expected a whole number from 0 to 18446744073709551615";
        return {};
      },
      "UINT64");
}

std::string unknown_subcommand(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* at = &app;
  std::string chain = app.get_name().empty() ? "magellan" : app.get_name();
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return {};  // options (and their values) from here on
    const auto subs = at->get_subcommands([&](const CLI::App* s) { return s->check_name(word); });
    if (!subs.empty()) {
      at = subs.front();
      chain += " " + at->get_name();
      continue;
    }
    if (at->get_require_subcommand_min() == 0) return {};  // a positional argument of a command
    std::string names;
    for (const CLI::App* s : at->get_subcommands(nullptr)) names += (names.empty() ? "" : ", ") + s->get_name();
    return "unknown subcommand '" + hal::io::printable(word) + "' of '" + chain + "'; the subcommands are: " +
           names + " (`" + chain + " --help` explains each)";
  }
  return {};
}

void check_files(const std::vector<FileUse>& inputs, const std::vector<FileUse>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const FileUse& out = outputs[i];
    if (out.path.empty()) continue;
    for (const FileUse& in : inputs)
      if (!in.path.empty() && same_file(out.path, in.path))
        throw std::runtime_error(out.option + " " + out.path + " is the same file as " + in.option + " " +
                                 in.path + ": writing it would destroy the input; choose another file");
    struct stat st {};
    // Devices (/dev/null, a terminal) may take several outputs at once.
    const bool device = identity(out.path, st) && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
    for (std::size_t k = 0; k < i && !device; ++k)
      if (!outputs[k].path.empty() && same_file(out.path, outputs[k].path))
        throw std::runtime_error(out.option + " " + out.path + " is the same file as " + outputs[k].option +
                                 " " + outputs[k].path + ": one would overwrite the other");
    if (const std::string why = unwritable(out); !why.empty())
      throw std::runtime_error(out.option + " " + out.path + " " + why);
  }
}

void check_adaptable_map(const std::string& db) {
  const host::StoredMap m = host::stored_map(db);
  if (m != host::StoredMap::kWhole)
    throw std::runtime_error("--adapt on writes the adapted room grids back to --db " + db + ", but " +
                             (m == host::StoredMap::kUnfinished ? "its map's teaching never finished"
                              : fs::exists(db)                  ? "it holds no taught map"
                                                                : "there is no such file") +
                             "; teach the world into it first, or check the path");
  if (const std::string why = unwritable({"--db", db, true}); !why.empty())
    throw std::runtime_error("--adapt on writes the adapted room grids back to --db " + db + ", which " + why);
}

std::string world_file(const std::string& world) {
  return hal::sim::names_builtin_world(world) ? std::string() : world;
}

}  // namespace magellan::app

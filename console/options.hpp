// The console's command line (CLI11).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace magellan::console {

struct Options {
  std::string world;  // empty: inspect the database only
  std::string db = "magellan.db";
  std::uint64_t seed = 1;
  std::string people = "on";
  std::string script;
  std::string screenshot;  // write this PNG after the script and exit
  int frames = 3;          // frames drawn after the script before the screenshot
  std::string size = "1600x1000";
  int width = 1600, height = 1000;  // from size
  bool frame_stats = false;
  std::string command_line;  // as given, for the run record
};

// Registers every option on app, filling o when app parses.
void add_options(CLI::App& app, Options& o);
// After parsing: the size split, the combinations checked (throws CLI::ValidationError).
void finish_options(Options& o, int argc, char** argv);

}  // namespace magellan::console

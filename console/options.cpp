#include "console/options.hpp"

#include <cstdio>

namespace magellan::console {

void add_options(CLI::App& app, Options& o) {
  app.add_option("--world", o.world,
                 "world to simulate: a TOML file or a built-in name (ncarai, stanford, racks, corridor, offices); "
                 "without one the database is opened for inspection only");
  app.add_option("--db", o.db, "the database to load and teach into (created when missing)")->capture_default_str();
  app.add_option("--seed", o.seed, "simulator seed")->capture_default_str();
  app.add_option("--people", o.people, "people walking: on or off")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  app.add_option("--script", o.script, "operator actions to run, one per line (docs/console.md)")->check(CLI::ExistingFile);
  app.add_option("--screenshot", o.screenshot, "after the script, draw --frames frames, write this PNG and exit");
  app.add_option("--frames", o.frames, "frames drawn after the script before the screenshot")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--size", o.size, "window (and screenshot) size, WIDTHxHEIGHT")->capture_default_str();
  app.add_flag("--frame-stats", o.frame_stats, "print the median, 95th percentile and slowest frame time at exit");
}

void finish_options(Options& o, int argc, char** argv) {
  char x = 0;
  if (std::sscanf(o.size.c_str(), "%d%c%d", &o.width, &x, &o.height) != 3 || x != 'x' || o.width < 320 ||
      o.height < 240 || o.width > 8192 || o.height > 8192)
    throw CLI::ValidationError("--size", "expected WIDTHxHEIGHT between 320x240 and 8192x8192, not '" + o.size + "'");
  if (o.world.empty() && !o.script.empty())
    throw CLI::ValidationError("--script", "a script acts on a robot: it needs --world");
  o.command_line = "magellan-console";
  for (int i = 1; i < argc; ++i) o.command_line += std::string(" ") + argv[i];
}

}  // namespace magellan::console

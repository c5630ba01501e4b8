// magellan: the headless onboard program. A thin composition root: parse the command line,
// build the backend and the controller, run, report.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "magellan " MAGELLAN_VERSION
      " - MAGELLAN controller for a Nomad 200: evidence grids, place recognition,\n"
      "continuous localization and adaptive navigation. Worlds are TOML files or the built-in\n"
      "names 'ncarai' and 'stanford' (docs/worlds.md)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", MAGELLAN_VERSION);
  magellan::app::add_sim_command(app);
  magellan::app::add_teach_command(app);
  magellan::app::add_recognize_command(app);
  magellan::app::add_db_command(app);
  magellan::app::add_map_command(app);
  magellan::app::add_localize_command(app);
  magellan::app::add_carmen_command(app);
  magellan::app::add_experiment_command(app);
  magellan::app::add_navigate_command(app);
  magellan::app::add_links_command(app);
  magellan::app::add_replay_command(app);
  // CLI11 would answer a mistyped subcommand with "A subcommand is required".
  if (const std::string unknown = magellan::app::unknown_subcommand(app, argc, argv); !unknown.empty())
    return app.exit(CLI::ExtrasError(unknown, CLI::ExitCodes::ExtrasError));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::bad_alloc&) {
    std::cerr << "magellan: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "magellan: " << e.what() << '\n';
    return 1;
  }
  // The report is output too: a full disk or a closed pipe must not pass for success.
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "magellan: cannot write the report to standard output\n";
    return 1;
  }
  return 0;
}

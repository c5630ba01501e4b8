// Subcommands of the `magellan` program; each file registers one on the CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

namespace magellan::app {

void add_sim_command(CLI::App& app);
void add_teach_command(CLI::App& app);
void add_recognize_command(CLI::App& app);
void add_db_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_localize_command(CLI::App& app);
void add_carmen_command(CLI::App& app);
void add_experiment_command(CLI::App& app);
void add_navigate_command(CLI::App& app);
void add_links_command(CLI::App& app);
void add_replay_command(CLI::App& app);

}  // namespace magellan::app

// `magellan links`: the place network's links with their learned confidences (what the
// link_confidence view shows), and with --history every change of each (link_events).
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "host/link_log.hpp"

namespace magellan::app {

void add_links_command(CLI::App& app) {
  struct Args {
    std::string db = "magellan.db";
    bool history = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("links", "The place network's confidences and their history");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_flag("--history", args->history, "Every confidence change, per link, oldest first");
  cmd->callback([args] { std::cout << host::links_report(args->db, args->history); });
}

}  // namespace magellan::app

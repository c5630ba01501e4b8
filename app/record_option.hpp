// `--record PATH` for a subcommand that runs the controller: the option, and the recorder
// it attaches (host/replay/recorder.hpp, docs/replay.md).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "host/tick_observer.hpp"

namespace magellan::app {

void add_record_option(CLI::App& cmd, std::string& path);

// A recorder of the run into path (empty path: none). world is as given on the command line.
host::ObserverFactory recorder(const std::string& path, const std::string& command, const std::string& world,
                               std::uint64_t seed, const std::string& db);

}  // namespace magellan::app

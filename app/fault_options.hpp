// `--fault KIND:key=value,...` (repeatable) on the simulated subcommands, and the faults a run
// arms: the world file's [[fault]] tables, then those of the command line (docs/faults.md).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <toml++/toml.h>
#include <vector>

#include "hal/sim/world.hpp"
#include "host/failsafe_tally.hpp"

namespace magellan::app {

// Adds --fault to cmd, each spec checked as it is parsed.
void add_fault_option(CLI::App* cmd, std::vector<std::string>* specs);
// The specs' faults, in order.
std::vector<hal::sim::Fault> parse_faults(const std::vector<std::string>& specs);
// The world's faults followed by the specs'.
std::vector<hal::sim::Fault> faults_of(const hal::sim::World& world, const std::vector<std::string>& specs);
// "sonar-stuck:sensor=3,range=1,start=0; ..." or "none".
std::string fault_list(const std::vector<hal::sim::Fault>& faults);
// The faults as JSON (their specs), for the reports of runs with faults.
toml::array faults_json(const std::vector<hal::sim::Fault>& faults);
// The failsafes' events by what they say, and the collisions (simulated truth).
toml::table failsafes_json(const host::FailsafeTally& tally, std::uint64_t collisions);

}  // namespace magellan::app

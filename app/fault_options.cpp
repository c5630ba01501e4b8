#include "app/fault_options.hpp"

#include <stdexcept>

namespace magellan::app {

void add_fault_option(CLI::App* cmd, std::vector<std::string>* specs) {
  std::string help = "Inject a fault into the simulated robot once the map is ready, e.g. "
                     "sonar-stuck:sensor=3,range=1.2,start=10 (repeatable; docs/faults.md). Kinds and keys "
                     "(every one also takes start= and duration= in s):";
  for (const std::string& line : hal::sim::fault_usage()) help += "\n  " + line;
  cmd->add_option("--fault", *specs, help)
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& spec) {
            try {
              hal::sim::parse_fault_spec(spec);
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
            return std::string();
          },
          "FAULT"));
}

std::vector<hal::sim::Fault> parse_faults(const std::vector<std::string>& specs) {
  std::vector<hal::sim::Fault> faults;
  for (const std::string& s : specs) faults.push_back(hal::sim::parse_fault_spec(s));
  return faults;
}

std::vector<hal::sim::Fault> faults_of(const hal::sim::World& world, const std::vector<std::string>& specs) {
  std::vector<hal::sim::Fault> faults = world.faults;
  for (hal::sim::Fault& f : parse_faults(specs)) faults.push_back(f);
  return faults;
}

std::string fault_list(const std::vector<hal::sim::Fault>& faults) {
  std::string s;
  for (const hal::sim::Fault& f : faults) s += (s.empty() ? "" : "; ") + hal::sim::describe(f);
  return s.empty() ? "none" : s;
}

toml::array faults_json(const std::vector<hal::sim::Fault>& faults) {
  toml::array list;
  for (const hal::sim::Fault& f : faults) list.push_back(hal::sim::describe(f));
  return list;
}

toml::table failsafes_json(const host::FailsafeTally& tally, std::uint64_t collisions) {
  toml::table events;
  for (const auto& [key, n] : tally.counts()) events.insert(key, n);
  return toml::table{{"events", events}, {"collisions", static_cast<std::int64_t>(collisions)}};
}

}  // namespace magellan::app

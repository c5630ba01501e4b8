// `magellan navigate`: one trip over the place network of a taught map (--db), printing each
// step: the start recognized, the plan with the links' confidences, each traversal and its
// confirmation, re-plans (host/sim/experiment.hpp).
#include <iostream>
#include <memory>
#include <string>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "app/record_option.hpp"
#include "host/report.hpp"
#include "host/sim/experiment.hpp"

namespace magellan::app {

namespace {

struct NavigateArgs {
  host::sim::ExperimentOptions o;
  std::string json;
  std::string record;
};

void run(NavigateArgs& a) {
  check_files({{"--world", world_file(a.o.world)}}, {{"--db", a.o.db, true}, {"--json", a.json}, {"--record", a.record}});
  a.o.observe = recorder(a.record, "navigate", a.o.world, a.o.seed, a.o.db);
  const host::sim::ExperimentResult r = host::sim::run_experiment(
      a.o, [](int, const controller::core::Event&, const std::string& text) {
        if (!text.empty()) std::cout << text << '\n';
      });
  const host::sim::TaskRecord& t = r.tasks.front();
  std::cout << "\n" << (t.succeeded ? "arrived at " : "did not arrive at ") << t.to << ": " << t.links << " links, "
            << t.failures << " failures, path " << host::fixed(t.path_m, 1) << " m (shortest "
            << host::fixed(t.shortest_m, 1) << " m), " << host::fixed(t.sim_s, 0) << " s, " << t.collisions
            << " contacts; final pose error " << host::fixed(t.arrival_err_in, 1) << " in / "
            << host::fixed(t.arrival_err_deg, 1) << " deg\n";
  if (!a.json.empty()) {
    toml::array visited;
    for (const std::string& v : t.visited) visited.push_back(v);
    host::write_json(a.json, toml::table{{"from", t.from}, {"to", t.to}, {"succeeded", t.succeeded},
                                         {"outcome", t.outcome}, {"links", t.links}, {"failures", t.failures},
                                         {"path_m", t.path_m}, {"shortest_m", t.shortest_m}, {"sim_s", t.sim_s},
                                         {"collisions", t.collisions}, {"arrival_err_in", t.arrival_err_in},
                                         {"visited", visited}});
  }
  if (!a.record.empty()) std::cout << "recorded the trip into " << a.record << '\n';
  if (!t.succeeded) throw std::runtime_error("navigation to " + t.to + " failed: " + t.outcome);
}

}  // namespace

void add_navigate_command(CLI::App& app) {
  auto args = std::make_shared<NavigateArgs>();
  CLI::App* cmd = app.add_subcommand("navigate", "One trip to a place over the adaptive place network");
  cmd->add_option("--world", args->o.world, "World file, or a built-in world name")->capture_default_str();
  cmd->add_option("--db", args->o.db, "Database holding the taught map (taught into it when it has none)")->required();
  cmd->add_option("--to", args->o.trip_to, "The place to go to")->required();
  cmd->add_option("--from", args->o.trip_from, "The place the robot is put down near (default: the world's start pose)");
  cmd->add_option("--seed", args->o.seed, "Seed of the simulator")->capture_default_str()->check(seed_number());
  cmd->add_option("--kidnap-at", args->o.kidnap_at_s, "Seconds into the trip at which the robot is carried to another room")
      ->check(finite_in(0.0, 1e6));
  cmd->add_option("--json", args->json, "Also write the trip's figures as JSON to this file");
  add_record_option(*cmd, args->record);
  cmd->callback([args] { run(*args); });
}

}  // namespace magellan::app

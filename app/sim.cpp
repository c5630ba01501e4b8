// `magellan sim`: drives the world's scripted tour with go-to-pose on odometry alone and
// reports how far dead reckoning drifted from the simulated truth (host/sim/tour_run.hpp).
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "hal/io/robot_config_file.hpp"
#include "host/report.hpp"
#include "host/sim/tour_run.hpp"

namespace magellan::app {

namespace {

using host::fixed;
using host::kInchesPerMetre;

struct SimArgs {
  std::string world = "ncarai";
  std::string robot;  // empty: built-in configuration
  double seconds = 600.0;
  std::uint64_t seed = 1;
  std::string json;
  bool no_people = false;
};

void print(const SimArgs& a, const hal::sim::World& world, const host::sim::TourRun& r) {
  const hal::sim::SimStats& st = r.stats;
  // What was run: whole control periods, so --seconds 0.1 reads 0.1 s, not 0 s.
  const double s = r.simulated_s;
  std::cout << "magellan sim: world " << world.name << ", " << fixed(s, s == std::floor(s) ? 0 : 1)
            << " s simulated, seed " << a.seed << ", people " << (a.no_people ? "off" : "on")
            << "\n\n";
  host::Table t({"figure", "value", "paper units"});
  t.row({"distance driven", fixed(st.distance_m, 2) + " m", fixed(st.distance_m * kInchesPerMetre / 12.0, 1) + " ft"});
  t.row({"odometry error, translation", fixed(r.odometry_error_m, 3) + " m",
         fixed(r.odometry_error_m * kInchesPerMetre, 1) + " in"});
  t.row({"odometry error, heading", fixed(r.odometry_heading_error_deg, 2) + " deg", ""});
  t.row({"sonar readings", std::to_string(st.sonar_readings), ""});
  t.row({"  of which specular", std::to_string(st.specular_readings),
         fixed(st.sonar_readings ? 100.0 * st.specular_readings / st.sonar_readings : 0.0, 1) + " %"});
  t.row({"IR readings", std::to_string(st.ir_readings), ""});
  t.row({"laser readings", std::to_string(st.laser_readings), ""});
  t.row({"tour waypoints reached / failed", std::to_string(r.goals_reached) + " / " + std::to_string(r.goals_failed), ""});
  t.row({"bumps", std::to_string(r.bumps), ""});
  std::cout << t.render();
}

void write_json(const SimArgs& a, const hal::sim::World& world, const host::sim::TourRun& r) {
  auto count = [](std::uint64_t n) { return static_cast<std::int64_t>(n); };
  toml::table j{{"world", world.name},
                {"seconds", a.seconds},
                {"simulated_s", r.simulated_s},
                {"seed", static_cast<std::int64_t>(a.seed)},
                {"distance_m", r.stats.distance_m},
                {"odometry_error_m", r.odometry_error_m},
                {"odometry_heading_error_deg", r.odometry_heading_error_deg},
                {"sonar_readings", count(r.stats.sonar_readings)},
                {"specular_readings", count(r.stats.specular_readings)},
                {"ir_readings", count(r.stats.ir_readings)},
                {"laser_readings", count(r.stats.laser_readings)},
                {"goals_reached", count(r.goals_reached)},
                {"goals_failed", count(r.goals_failed)},
                {"bumps", count(r.bumps)}};
  host::write_json(a.json, j);
  std::cout << "\nwrote " << a.json << '\n';
}

void run_sim(const SimArgs& a) {
  check_files({{"--world", world_file(a.world)}, {"--robot", a.robot}}, {{"--json", a.json}});
  const hal::sim::World world = hal::sim::load_world(a.world);
  const hal::RobotConfig robot = a.robot.empty() ? hal::io::default_robot_config() : hal::io::load_robot_config(a.robot);
  host::sim::TourRun r;
  {
    host::Progress progress("sim " + world.name, 100);
    r = host::sim::run_tour(world, robot, a.seconds, a.seed, !a.no_people,
                            [&](std::uint64_t done, std::uint64_t total) { progress.update(done * 100 / total); });
  }
  print(a, world, r);
  if (!a.json.empty()) write_json(a, world, r);
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sim",
      "Drive the world's scripted tour on odometry alone and report the drift from the\n"
      "simulated truth (distance, odometry error, sensor reading counts, specular echoes).");
  cmd->add_option("--world", args->world, "World file, or a built-in world: ncarai, stanford")
      ->capture_default_str();
  cmd->add_option("--robot", args->robot, "Robot configuration file (default: built-in Nomad 200)");
  cmd->add_option("--seconds", args->seconds, "Simulated time to drive, seconds")
      ->capture_default_str()->check(finite_in(0.1, 1e7));
  cmd->add_option("--seed", args->seed, "Seed of the simulator's noise")->capture_default_str()->check(seed_number());
  cmd->add_option("--json", args->json, "Also write the figures as JSON to this file");
  cmd->add_flag("--no-people", args->no_people, "Leave the world's people out");
  cmd->callback([args] { run_sim(*args); });
}

}  // namespace magellan::app

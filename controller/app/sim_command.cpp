// `magellan sim`: drives the world's scripted tour with the skeleton go-to-pose behaviour on
// odometry alone and reports how far dead reckoning drifted from the simulated truth.
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "controller/app/commands.hpp"
#include "controller/app/host.hpp"
#include "controller/app/report.hpp"
#include "controller/core/controller.hpp"
#include "hal/sim/simulator.hpp"

namespace magellan::app {

namespace {

struct SimArgs {
  std::string world = "ncarai";
  std::string robot;  // empty: built-in configuration
  double seconds = 600.0;
  std::uint64_t seed = 1;
  std::string json;
  bool no_people = false;
};

void run_sim(const SimArgs& a) {
  using controller::core::Command;
  using controller::core::CommandType;
  using controller::core::Event;
  using controller::core::EventType;

  sim::World world = sim::load_world(a.world);
  if (world.tour.empty()) throw std::runtime_error(world.source + ": the world has no tour to drive");
  const hal::RobotConfig robot = a.robot.empty() ? hal::default_robot_config()
                                                 : hal::load_robot_config(a.robot);
  sim::Simulator simulator(world, robot, sim::default_sim_config(), a.seed);
  simulator.set_people_enabled(!a.no_people);
  controller::core::Controller ctl(robot, controller::core::ControllerOptions{});
  Host host(simulator, ctl);

  // The operator tells the robot where it starts; from then on it has odometry only.
  Command set;
  set.type = CommandType::kSetPose;
  set.pose = world.start;
  ctl.submit(set);

  std::size_t next = 0;
  std::uint32_t id = 0;
  std::uint64_t goals_reached = 0, goals_failed = 0, bumps = 0;
  auto send_next = [&] {
    Command go;
    go.type = CommandType::kGoToPose;
    go.pose = {world.tour[next].x, world.tour[next].y, 0.0};
    go.id = ++id;
    ctl.submit(go);
    next = (next + 1) % world.tour.size();
  };
  send_next();

  const auto ticks = static_cast<std::uint64_t>(std::llround(a.seconds / robot.period_s()));
  Progress progress("sim " + world.name, ticks);
  for (std::uint64_t t = 0; t < ticks; ++t) {
    host.step([&](const Event& e) {
      if (e.type == EventType::kGoalReached) ++goals_reached;
      if (e.type == EventType::kGoalFailed) ++goals_failed;
      if (e.type == EventType::kBumped) ++bumps;
      if (e.type == EventType::kGoalReached || e.type == EventType::kGoalFailed) send_next();
    });
    progress.update(t + 1);
  }

  const sim::SimStats& st = simulator.stats();
  const hal::Pose2 odo = simulator.encoder_pose();
  const hal::Pose2 truth = simulator.truth().pose;
  const double err_m = std::hypot(odo.x - truth.x, odo.y - truth.y);
  const double err_deg = std::abs(hal::rad_to_deg(hal::wrap_angle(odo.theta - truth.theta)));

  std::cout << "magellan sim: world " << world.name << ", " << fixed(a.seconds, 0)
            << " s simulated, seed " << a.seed << ", people " << (a.no_people ? "off" : "on")
            << "\n\n";
  Table t({"figure", "value", "paper units"});
  t.row({"distance driven", fixed(st.distance_m, 2) + " m", fixed(st.distance_m * kInchesPerMetre / 12.0, 1) + " ft"});
  t.row({"odometry error, translation", fixed(err_m, 3) + " m", fixed(err_m * kInchesPerMetre, 1) + " in"});
  t.row({"odometry error, heading", fixed(err_deg, 2) + " deg", ""});
  t.row({"sonar readings", std::to_string(st.sonar_readings), ""});
  t.row({"  of which specular", std::to_string(st.specular_readings),
         fixed(st.sonar_readings ? 100.0 * st.specular_readings / st.sonar_readings : 0.0, 1) + " %"});
  t.row({"IR readings", std::to_string(st.ir_readings), ""});
  t.row({"laser readings", std::to_string(st.laser_readings), ""});
  t.row({"tour waypoints reached / failed", std::to_string(goals_reached) + " / " + std::to_string(goals_failed), ""});
  t.row({"bumps", std::to_string(bumps), ""});
  std::cout << t.render();

  if (!a.json.empty()) {
    toml::table j{{"world", world.name},
                  {"seconds", a.seconds},
                  {"seed", static_cast<std::int64_t>(a.seed)},
                  {"distance_m", st.distance_m},
                  {"odometry_error_m", err_m},
                  {"odometry_heading_error_deg", err_deg},
                  {"sonar_readings", static_cast<std::int64_t>(st.sonar_readings)},
                  {"specular_readings", static_cast<std::int64_t>(st.specular_readings)},
                  {"ir_readings", static_cast<std::int64_t>(st.ir_readings)},
                  {"laser_readings", static_cast<std::int64_t>(st.laser_readings)},
                  {"goals_reached", static_cast<std::int64_t>(goals_reached)},
                  {"goals_failed", static_cast<std::int64_t>(goals_failed)},
                  {"bumps", static_cast<std::int64_t>(bumps)}};
    write_json(a.json, j);
    std::cout << "\nwrote " << a.json << '\n';
  }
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
      ->capture_default_str()->check(CLI::Range(0.1, 1e7));
  cmd->add_option("--seed", args->seed, "Seed of the simulator's noise")->capture_default_str();
  cmd->add_option("--json", args->json, "Also write the figures as JSON to this file");
  cmd->add_flag("--no-people", args->no_people, "Leave the world's people out");
  cmd->callback([args] { run_sim(*args); });
}

}  // namespace magellan::app

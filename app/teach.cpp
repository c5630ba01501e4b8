// `magellan teach`: builds every room grid from the world's mapping viewpoints and a place grid
// at every place (paper 3.1), then stores the map, its room transforms and its links
// (host::TeachingWriter: a first map grid by grid as it is taught, a replacing one in one
// transaction at the end).
#include <iostream>
#include <memory>
#include <string>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "hal/io/robot_config_file.hpp"
#include "host/look_alikes.hpp"
#include "host/map_database.hpp"
#include "host/report.hpp"
#include "host/sim/teaching.hpp"

namespace magellan::app {

namespace {

using host::fixed;

struct TeachArgs {
  std::string world = "ncarai";
  std::string db = "magellan.db";
  bool replace = false;
  std::string people = "on";
  std::string layout;
  std::uint64_t seed = 1;
};

std::string cell_counts(const controller::grid::EvidenceGrid& g) {
  using controller::grid::CellState;
  return std::to_string(g.count(CellState::kOccupied)) + " / " + std::to_string(g.count(CellState::kFree)) +
         " / " + std::to_string(g.count(CellState::kUnknown));
}

void print(const TeachArgs& a, const hal::sim::World& world, const controller::map::WorldMap& map,
           const host::sim::TeachReport& rep) {
  std::cout << "magellan teach: world " << world.name << ", layout "
            << (a.layout.empty() ? "as built" : a.layout) << ", people " << a.people << ", seed "
            << a.seed << "\n\n";
  host::Table rooms({"room", "viewpoints", "occupied / free / unknown cells"});
  for (const controller::map::RoomId i : controller::map::rooms(map))
    rooms.row({std::string(map.room(i).name.view()), std::to_string(map.room(i).viewpoints),
               cell_counts(map.room(i).grid)});
  std::cout << rooms.render() << '\n';
  host::Table places({"place", "room", "x m", "y m", "heading deg", "occupied / free / unknown cells"});
  for (const controller::map::PlaceId i : controller::map::places(map)) {
    const controller::map::Place& p = map.place(i);
    places.row({std::string(p.name.view()), std::string(map.room(p.room).name.view()), fixed(p.pose_in_room.x, 3),
                fixed(p.pose_in_room.y, 3), fixed(hal::rad_to_deg(p.pose_in_room.theta), 1), cell_counts(p.grid)});
  }
  std::cout << places.render() << '\n';
  const double alias = controller::recognition::RecognizerOptions{}.alias_distinctness;
  const auto groups = host::look_alike_groups(map, alias);
  std::cout << "look-alike places (under " << fixed(alias, 2)
            << " of either's evidence unexplained by the other; recognition among them needs context): "
            << (groups.empty() ? "none" : std::to_string(groups.size()) + " group" + (groups.size() > 1 ? "s" : "")) << '\n';
  for (const auto& g : groups) {
    std::string line;
    for (const auto& n : g) line += (line.empty() ? "  " : ", ") + n;
    std::cout << line << '\n';
  }
  std::cout << '\n';
  std::cout << rep.links << " directed links, " << rep.transforms << " room transforms; "
            << fixed(rep.sweep_seconds_mean, 1) << " s simulated per sweep, "
            << fixed(rep.simulated_seconds, 0) << " s in all\n"
            << rep.sonar_dropped << " of " << rep.sonar_readings
            << " sonar readings dropped: echoes from beyond the laser's nearest surface in the cone\n";
  std::cout << "wrote " << a.db << '\n';
}

void run_teach(const TeachArgs& a) {
  // Build.
  check_files({{"--world", world_file(a.world)}}, {{"--db", a.db, true}});
  if (!a.replace && host::stored_map(a.db) == host::StoredMap::kWhole)
    throw std::runtime_error(a.db + ": already holds a taught map; pass --replace to overwrite it");
  const hal::sim::World world = hal::sim::load_world(a.world);
  const hal::RobotConfig robot = hal::io::default_robot_config();
  hal::sim::Simulator simulator(world, robot, hal::sim::default_sim_config(), a.seed);
  simulator.set_people_enabled(a.people == "on");
  if (!a.layout.empty()) simulator.apply_layout(a.layout);  // throws on a layout the world lacks
  controller::core::Controller ctl(robot, host::sim::options_for(world));
  host::RunLoop loop(simulator, ctl);
  host::TeachingWriter writer(a.db, a.replace,
                              {world.name, a.seed,
                               "teach --world " + a.world + " --people " + a.people +
                                   (a.layout.empty() ? "" : " --layout " + a.layout)});

  // Run: sweep everywhere, persisting each grid as it is taught, then the network.
  host::sim::TeachReport rep;
  const auto persist = [&](const controller::core::Event& e) { writer.on_event(e, ctl); };
  {
    host::Progress progress("teaching " + world.name, 1000);
    rep = host::sim::teach_world(
        simulator, loop, [&](int d, int t) { progress.update(static_cast<std::uint64_t>(d * 1000 / t)); },
        persist);
  }
  host::sim::apply_network(loop, rep, persist);
  writer.finish(ctl);

  // Report.
  print(a, world, ctl.map(), rep);
}

}  // namespace

void add_teach_command(CLI::App& app) {
  auto args = std::make_shared<TeachArgs>();
  CLI::App* cmd = app.add_subcommand(
      "teach",
      "Teach a world: sweep at every mapping viewpoint into its room grid and at every place\n"
      "into a place grid, then store rooms, places, room transforms and links in the database.");
  cmd->add_option("--world", args->world, "World file, or a built-in world: ncarai, stanford")->capture_default_str();
  cmd->add_option("--db", args->db, "Database to write")->capture_default_str();
  cmd->add_flag("--replace", args->replace, "Overwrite a map already in the database");
  cmd->add_option("--people", args->people, "People walking through while teaching")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--layout", args->layout,
                  "Furniture layout to teach the world in (e.g. rearranged; default: as built)");
  cmd->add_option("--seed", args->seed, "Seed of the simulator")->capture_default_str()->check(seed_number());
  cmd->callback([args] { run_teach(*args); });
}

}  // namespace magellan::app

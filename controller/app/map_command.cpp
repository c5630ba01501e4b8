// `magellan map export` / `map import`: a stored room or place grid to and from a ROS
// map_server PGM + YAML pair (storage/map_files.hpp), for viewing and editing with other tools.
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "controller/app/commands.hpp"
#include "controller/app/report.hpp"
#include "storage/database.hpp"
#include "storage/map_files.hpp"
#include "storage/map_store.hpp"

namespace magellan::app {

namespace {

struct ExportArgs {
  std::string db;
  std::string room;
  std::string place;
  std::string out;
};

struct ImportArgs {
  std::string db;
  std::string room;
  std::string in;
  std::string frame;
  bool replace = false;
};

std::string joined(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void print_grid(const std::string& title, const storage::GridRecord& g) {
  std::size_t occupied = 0, free = 0;
  for (const auto c : g.cells) {
    occupied += c > 0;
    free += c < 0;
  }
  Table t({"figure", "value", "paper units"});
  t.row({"size", std::to_string(g.width) + " x " + std::to_string(g.height) + " cells", ""});
  t.row({"resolution", fixed(g.resolution_m, 4) + " m", fixed(g.resolution_m * kInchesPerMetre, 3) + " in"});
  t.row({"centre in room frame", fixed(g.origin.x, 3) + ", " + fixed(g.origin.y, 3) + " m",
         fixed(hal::rad_to_deg(g.origin.theta), 1) + " deg"});
  t.row({"occupied cells", std::to_string(occupied), ""});
  t.row({"free cells", std::to_string(free), ""});
  t.row({"unknown cells", std::to_string(g.cells.size() - occupied - free), ""});
  std::cout << title << "\n\n" << t.render();
}

void run_export(const ExportArgs& a) {
  if (a.room.empty() == a.place.empty())
    throw std::runtime_error("map export: give exactly one of --room and --place");
  storage::Database db(a.db, storage::OpenMode::kReadOnly);
  storage::MapStore maps(db);
  storage::GridRecord grid;
  std::string what;
  if (!a.room.empty()) {
    const auto room = maps.read_room(a.room);
    if (!room)
      throw std::runtime_error(a.db + ": no room named '" + a.room + "' (rooms: " +
                               joined(maps.room_names()) + ")");
    grid = room->grid;
    what = "room '" + a.room + "'";
  } else {
    const auto place = maps.read_place(a.place);
    if (!place)
      throw std::runtime_error(a.db + ": no place named '" + a.place + "' (places: " +
                               joined(maps.place_names()) + ")");
    grid = place->grid;
    what = "place '" + a.place + "' (room '" + place->room + "')";
  }
  const std::string image = storage::export_map_files(grid, a.out, "magellan " + what + " from " + a.db);
  print_grid("magellan map export: " + what + " -> " + a.out + " + " + image, grid);
}

void run_import(const ImportArgs& a) {
  storage::GridRecord grid = storage::import_map_files(a.in);
  storage::Database db(a.db, storage::OpenMode::kReadWrite);
  storage::MapStore maps(db);
  const auto existing = maps.read_room(a.room);
  if (existing && !a.replace)
    throw std::runtime_error(a.db + ": room '" + a.room +
                             "' already exists; use --replace to overwrite its grid");
  storage::RoomRecord room{a.room, a.frame.empty() && existing ? existing->frame : a.frame, grid};
  maps.write_room(room);
  print_grid("magellan map import: " + a.in + " -> room '" + a.room + "' in " + a.db, grid);
}

}  // namespace

void add_map_command(CLI::App& app) {
  CLI::App* map = app.add_subcommand(
      "map", "Export or import a room or place grid as a ROS map_server PGM + YAML pair.");
  map->require_subcommand(1);

  auto ex = std::make_shared<ExportArgs>();
  CLI::App* e = map->add_subcommand(
      "export",
      "Write a stored room or place grid as FILE.yaml + FILE.pgm (occupied 0, free 254,\n"
      "unknown 205; origin = lower-left corner in the room frame).");
  e->add_option("--db", ex->db, "Database file")->required();
  e->add_option("--room", ex->room, "Room whose grid to export");
  e->add_option("--place", ex->place, "Place whose grid to export");
  e->add_option("--out", ex->out, "YAML file to write; the image goes beside it as .pgm")->required();
  e->callback([ex] { run_export(*ex); });

  auto im = std::make_shared<ImportArgs>();
  CLI::App* i = map->add_subcommand(
      "import",
      "Read a map_server YAML + PGM pair as a room grid (occupied -> positive log-odds,\n"
      "free -> negative, unknown -> prior). The database is created when missing.");
  i->add_option("--db", im->db, "Database file")->required();
  i->add_option("--room", im->room, "Room to store the grid as")->required();
  i->add_option("--in", im->in, "map_server YAML file")->required();
  i->add_option("--frame", im->frame, "Frame id of the room (default room/<name>)");
  i->add_flag("--replace", im->replace, "Overwrite the grid of an existing room");
  i->callback([im] { run_import(*im); });
}

}  // namespace magellan::app

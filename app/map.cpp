// `magellan map export` / `map import`: a stored room or place grid to and from a ROS
// map_server PGM + YAML pair (storage/map_files.hpp), for viewing and editing with other tools.
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "controller/core/options.hpp"
#include "host/report.hpp"
#include "storage/checker.hpp"
#include "storage/controller_map.hpp"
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

struct CompareArgs {
  std::string db;
  std::string with;
  std::string room;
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

// The room `name` of the database at db_path, or an error naming the rooms it has.
storage::RoomRecord room_or_throw(storage::MapStore& maps, const std::string& db_path,
                                  const std::string& name) {
  auto room = maps.read_room(name);
  if (!room)
    throw std::runtime_error(db_path + ": no room named '" + name + "' (rooms: " +
                             joined(maps.room_names()) + ")");
  return std::move(*room);
}

void print_grid(const std::string& title, const storage::GridRecord& g) {
  std::size_t occupied = 0, free = 0;
  for (const auto c : g.cells) {
    occupied += c > 0;
    free += c < 0;
  }
  host::Table t({"figure", "value", "paper units"});
  t.row({"size", std::to_string(g.width) + " x " + std::to_string(g.height) + " cells", ""});
  t.row({"resolution", host::fixed(g.resolution_m, 4) + " m", host::fixed(g.resolution_m * host::kInchesPerMetre, 3) + " in"});
  t.row({"centre in room frame", host::fixed(g.origin.x, 3) + ", " + host::fixed(g.origin.y, 3) + " m",
         host::fixed(hal::rad_to_deg(g.origin.theta), 1) + " deg"});
  t.row({"occupied cells", std::to_string(occupied), ""});
  t.row({"free cells", std::to_string(free), ""});
  t.row({"unknown cells", std::to_string(g.cells.size() - occupied - free), ""});
  std::cout << title << "\n\n" << t.render();
}

void run_export(const ExportArgs& a) {
  if (a.room.empty() == a.place.empty())
    throw std::runtime_error("map export: give exactly one of --room and --place");
  check_files({{"--db", a.db}}, {{"--out", a.out}, {"--out (its image)", storage::export_image_path(a.out)}});
  storage::Database db(a.db, storage::OpenMode::kReadOnly);
  storage::ReadTransaction read(db);
  storage::require_sound_map(db);
  storage::MapStore maps(db);
  storage::GridRecord grid;
  std::string what;
  if (!a.room.empty()) {
    grid = room_or_throw(maps, a.db, a.room).grid;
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
  check_files({{"--in", a.in}, {"--in (its image)", storage::map_image_path(a.in)}}, {{"--db", a.db, true}});
  storage::GridRecord grid = storage::import_map_files(a.in);
  // A grid the controller would refuse at load must not take the place of a usable one.
  const controller::grid::EvidenceGridOptions controller_grids = controller::core::ControllerOptions{}.grid;
  if (const std::string p = storage::controller_grid_problem(grid, controller_grids, true); !p.empty())
    throw std::runtime_error(a.in + ": cannot be a room grid: " + p + "; " + a.db + " was left as it was");
  storage::Database db(a.db, storage::OpenMode::kReadWrite);
  storage::MapStore maps(db);
  storage::Batch batch(db);
  const auto existing = maps.read_room(a.room);
  if (existing && !a.replace)
    throw std::runtime_error(a.db + ": room '" + a.room +
                             "' already exists; use --replace to overwrite its grid");
  storage::RoomRecord room{a.room, a.frame.empty() && existing ? existing->frame : a.frame, grid};
  maps.write_room(room);
  batch.commit();
  print_grid("magellan map import: " + a.in + " -> room '" + a.room + "' in " + a.db, grid);
}

// Cell by cell, the states of two databases' grids of each room (storage::compare_grids).
void run_compare(const CompareArgs& a) {
  storage::Database da(a.db, storage::OpenMode::kReadOnly);
  storage::Database db(a.with, storage::OpenMode::kReadOnly);
  storage::ReadTransaction read_a(da), read_b(db);
  storage::require_sound_map(da);
  storage::require_sound_map(db);
  storage::MapStore ma(da), mb(db);
  std::vector<std::string> rooms;
  if (!a.room.empty()) {
    rooms.push_back(a.room);
  } else {
    for (const auto& n : ma.room_names())
      if (mb.read_room(n)) rooms.push_back(n);
    if (rooms.empty())
      throw std::runtime_error(a.db + " and " + a.with + " have no room in common (rooms: " +
                               joined(ma.room_names()) + " and " + joined(mb.room_names()) + ")");
  }
  host::Table t({"room", "known in both", "agree", "occupied / free", "free / occupied", "known only in A",
           "known only in B"});
  auto row = [&t](const std::string& name, const storage::GridComparison& c) {
    t.row({name, std::to_string(c.both), std::to_string(c.agree), std::to_string(c.occupied_free),
           std::to_string(c.free_occupied), std::to_string(c.only_a), std::to_string(c.only_b)});
  };
  storage::GridComparison total;
  for (const auto& name : rooms) {
    storage::GridComparison c;
    try {
      c = storage::compare_grids(room_or_throw(ma, a.db, name).grid, room_or_throw(mb, a.with, name).grid);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("room '" + name + "': " + e.what());
    }
    total.both += c.both, total.agree += c.agree, total.occupied_free += c.occupied_free;
    total.free_occupied += c.free_occupied, total.only_a += c.only_a, total.only_b += c.only_b;
    row(name, c);
  }
  if (rooms.size() > 1) row("all", total);
  std::cout << "magellan map compare: A = " << a.db << ", B = " << a.with
            << " (occupied / free: occupied in A, free in B)\n\n"
            << t.render();
}

}  // namespace

void add_map_command(CLI::App& app) {
  CLI::App* map = app.add_subcommand(
      "map",
      "Export or import a room or place grid as a ROS map_server PGM + YAML pair, or compare the\n"
      "room grids of two databases.");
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

  auto cmp = std::make_shared<CompareArgs>();
  CLI::App* c = map->add_subcommand(
      "compare",
      "Compare the room grids of two databases cell by cell (e.g. a taught map against the same\n"
      "map after `localize --adapt on`, or against one taught in another layout): cells known in\n"
      "both, agreeing, occupied in one and free in the other, known in one only.");
  c->add_option("--db", cmp->db, "Database A")->required();
  c->add_option("--with", cmp->with, "Database B")->required();
  c->add_option("--room", cmp->room, "Only this room (default: every room both hold)");
  c->callback([cmp] { run_compare(*cmp); });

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

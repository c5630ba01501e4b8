// World files (TOML, documented in docs/worlds.md): parsing and validation. Every fault is a
// hal::io::ConfigError naming the file, the line and what was expected.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "hal/io/embedded_files.hpp"
#include "hal/io/input_file.hpp"
#include "hal/io/text_format.hpp"
#include "hal/io/toml_reader.hpp"
#include "hal/sim/floor_plan.hpp"
#include "hal/sim/world.hpp"
#include "hal/sim/world_geometry.hpp"

namespace magellan::hal::sim {

using hal::io::ConfigError;

namespace {

constexpr double kMaxCoordinate_m = 1000.0;  // a sanity bound that catches unit slips (mm)
constexpr double kMaxFurnitureSide_m = 20.0;
constexpr double kMinDoorWidth_m = 0.05;
constexpr double kMinTourLeg_m = 0.01;
// Names of furniture, doors, people, layouts and the world: only messages and hosts see them.
constexpr std::size_t kMaxOtherNameLength = 255;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}
// A point as messages show it: two decimals for coordinates in range, a short exponent form
// for the absurd ones (1e308 is not worth 309 digits).
std::string at(Vec2 p) {
  auto one = [](double v) { return std::abs(v) < 1e6 ? num(v) : hal::io::short_number(v); };
  std::string s = "(";  // appended, not added: GCC 12 warns falsely on "(" + string (bug 105329)
  s += one(p.x);
  s += ", ";
  s += one(p.y);
  s += ")";
  return s;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& source, std::string base_dir)
      : r_(text, source), base_dir_(std::move(base_dir)) {}

  World run() {
    const toml::table& root = r_.root();
    r_.only_keys(root, {"name", "description", "start", "tour", "wall", "furniture", "door",
                        "room", "place", "link", "viewpoint", "person", "task", "layout",
                        "floor_plan", "fault"},
                 "the world file");
    w_.source = r_.source();
    w_.name = r_.name(root, "name", kMaxOtherNameLength);
    w_.description = r_.string_or(root, "description", "");
    floor_plan(root);
    for (const toml::table* t : r_.tables(root, "wall", false)) wall(*t);
    for (const toml::table* t : r_.tables(root, "furniture", false))
      w_.furniture.push_back(furniture_item(*t, "[[furniture]]", w_.furniture));
    for (const toml::table* t : r_.tables(root, "door", false)) door(*t);
    solids_ = solid_segments(w_, w_.furniture);
    for (const toml::table* t : r_.tables(root, "room", true)) room(*t);
    for (const toml::table* t : r_.tables(root, "place", false)) place(*t);
    for (const toml::table* t : r_.tables(root, "link", false)) link(*t);
    for (const toml::table* t : r_.tables(root, "viewpoint", false)) viewpoint(*t);
    for (const toml::table* t : r_.tables(root, "person", false)) person(*t);
    for (const toml::table* t : r_.tables(root, "task", false)) task(*t);
    for (const toml::table* t : r_.tables(root, "layout", false)) layout(*t);
    for (const toml::table* t : r_.tables(root, "fault", false)) fault(*t);
    w_.start = pose(root, "start");
    spot(root.get("start"), w_.start.translation(), nullptr, "the start pose");
    if (root.contains("tour")) tour(root);
    return std::move(w_);
  }

 private:
  Vec2 checked(const toml::node* n, Vec2 p, std::string_view key) const {
    if (std::abs(p.x) > kMaxCoordinate_m || std::abs(p.y) > kMaxCoordinate_m)
      r_.fail(n, "'" + std::string(key) + "' point " + at(p) + " is out of range; coordinates are "
                 "metres within +-" + num(kMaxCoordinate_m));
    return p;
  }
  Vec2 point(const toml::table& t, std::string_view key) const {
    return checked(t.get(key), r_.point(t, key), key);
  }
  Pose2 pose(const toml::table& t, std::string_view key) const {
    const Pose2 p = r_.pose(t, key);
    checked(t.get(key), p.translation(), key);
    return p;
  }
  // Points with the line of each one, for messages about a single vertex.
  std::vector<std::pair<Vec2, const toml::node*>> points(const toml::table& t, std::string_view key,
                                                         std::size_t min_points) const {
    const std::vector<Vec2> pts = r_.points(t, key, min_points);
    const toml::array& arr = *t.get(key)->as_array();
    std::vector<std::pair<Vec2, const toml::node*>> out;
    for (std::size_t i = 0; i < pts.size(); ++i)
      out.emplace_back(checked(arr.get(i), pts[i], key), arr.get(i));
    return out;
  }
  template <typename T>
  void unique(const std::vector<T>& existing, const std::string& name, const toml::table& t,
              std::string_view what) const {
    for (const T& e : existing)
      if (e.name == name) r_.fail(t.get("name"), "duplicate " + std::string(what) + " name '" + name + "'");
  }

  // A place, viewpoint, start or tour point: inside its room (or some room), outside the
  // furniture and far enough from walls for the robot to stand there.
  void spot(const toml::node* n, Vec2 p, const Room* room, const std::string& what) const {
    if (room && !room->contains(p))
      r_.fail(n, what + " at " + at(p) + " is not inside room '" + room->name + "'");
    if (!room && !w_.room_at(p)) r_.fail(n, what + " at " + at(p) + " is not inside any room");
    if (const Furniture* f = furniture_at(w_.furniture, p))
      r_.fail(n, what + " at " + at(p) + " lies inside furniture '" + f->name + "'");
    const double c = clearance(solids_, p);
    if (c < kSpotClearance_m)
      r_.fail(n, what + " at " + at(p) + " is " + hal::io::number_beside(c, kSpotClearance_m) +
                 " m from a wall, door or furniture; keep at least " + num(kSpotClearance_m) +
                 " m clear (the robot's radius)");
  }

  void floor_plan(const toml::table& root) {
    const toml::table* t = r_.optional_table(root, "floor_plan");
    if (!t) return;
    r_.only_keys(*t, {"yaml", "pose"}, "[floor_plan]");
    const std::string yaml = r_.string(*t, "yaml");
    const Pose2 placement = t->contains("pose") ? pose(*t, "pose") : Pose2{};
    const std::filesystem::path p(yaml);
    const std::string path = p.is_absolute() ? yaml : (std::filesystem::path(base_dir_) / p).string();
    FloorPlan fp;
    try {
      fp = load_floor_plan(path);
    } catch (const hal::io::InputFileError& e) {
      // A YAML that cannot be read at all is the world file's fault, at its 'yaml' line.
      if (e.file() != path) throw;
      r_.fail(t->get("yaml"), "floor plan '" + path + "': " + e.message());
    }
    for (const Segment& s : fp.segments) {
      const Segment wall{placement.apply(s.a), placement.apply(s.b)};
      // The YAML's origin and resolution place these walls; the world's bound holds for them.
      for (const Vec2 q : {wall.a, wall.b})
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || std::abs(q.x) > kMaxCoordinate_m ||
            std::abs(q.y) > kMaxCoordinate_m)
          r_.fail(t->get("yaml"), "floor plan '" + path + "' puts a wall at " + at(q) + ", beyond +-" +
                                      num(kMaxCoordinate_m) + " m; check its origin and resolution");
      w_.walls.push_back(wall);
    }
  }

  void wall(const toml::table& t) {
    r_.only_keys(t, {"points", "closed"}, "[[wall]]");
    const auto pts = points(t, "points", 2);
    const bool closed = r_.boolean_or(t, "closed", false);
    if (closed && pts.size() < 3) r_.fail(t.get("closed"), "a closed wall needs at least 3 points");
    const std::size_t n = closed ? pts.size() : pts.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& [a, na] = pts[i];
      const Vec2 b = pts[(i + 1) % pts.size()].first;
      if ((b - a).norm() < 1e-6) r_.fail(na, "wall point " + at(a) + " repeats; consecutive points must differ");
      w_.walls.push_back({a, b});
    }
  }

  Furniture furniture_item(const toml::table& t, std::string_view where,
                           const std::vector<Furniture>& existing) const {
    r_.only_keys(t, {"name", "pose", "size"}, where);
    Furniture f;
    f.name = r_.name(t, "name", kMaxOtherNameLength);
    unique(existing, f.name, t, "furniture");
    f.pose = pose(t, "pose");
    const toml::node* size = t.get("size");
    std::tie(f.length_m, f.width_m) = r_.pair(t, "size", "[length_m, width_m]");
    for (double v : {f.length_m, f.width_m})
      if (!(v > 0.0 && v <= kMaxFurnitureSide_m))
        r_.fail(size, "furniture '" + f.name + "' size " + hal::io::short_number(v) + " m is out of range; expected "
                      "above 0 and at most " + num(kMaxFurnitureSide_m) + " m");
    return f;
  }

  void door(const toml::table& t) {
    r_.only_keys(t, {"name", "span", "closed"}, "[[door]]");
    Door d;
    d.name = r_.name(t, "name", kMaxOtherNameLength);
    unique(w_.doors, d.name, t, "door");
    const auto pts = points(t, "span", 2);
    if (pts.size() != 2) r_.fail(t.get("span"), "'span' must be two points [[x, y], [x, y]]");
    d.span = {pts[0].first, pts[1].first};
    if (d.span.length() < kMinDoorWidth_m) r_.fail(t.get("span"), "door '" + d.name + "' has no width");
    d.closed = r_.boolean_or(t, "closed", false);
    w_.doors.push_back(d);
  }

  void room(const toml::table& t) {
    r_.only_keys(t, {"name", "outline", "frame", "description"}, "[[room]]");
    Room rm;
    rm.name = r_.name(t, "name", kMaxNameLength);
    unique(w_.rooms, rm.name, t, "room");
    rm.description = r_.string_or(t, "description", "");
    const auto pts = points(t, "outline", 3);
    for (const auto& p : pts) rm.outline.push_back(p.first);
    if (std::abs(polygon_area(rm.outline)) < 0.1)
      r_.fail(t.get("outline"), "room '" + rm.name + "' outline encloses no area");
    rm.frame = pose(t, "frame");
    const Pose2 inv = rm.frame.inverse();
    const double half = 0.5 * kRoomGridSide_m;
    for (const auto& [v, n] : pts) {
      const Vec2 q = inv.apply(v);
      if (std::abs(q.x) > half + 1e-9 || std::abs(q.y) > half + 1e-9)
        r_.fail(n, "room '" + rm.name + "' does not fit its " + num(kRoomGridSide_m) +
                       " m (50 ft) grid: outline point " + at(v) + " is at " + at(q) +
                       " in the room frame; every point must be within +-" + num(half) + " m");
    }
    w_.rooms.push_back(std::move(rm));
  }

  const Room& known_room(const toml::table& t) const {
    const std::string name = r_.string(t, "room");
    const Room* rm = w_.find_room(name);
    if (!rm) r_.fail(t.get("room"), "unknown room '" + name + "'");
    return *rm;
  }
  std::string known_place(const toml::table& t, std::string_view key) const {
    const std::string name = r_.string(t, key);
    if (!w_.find_place(name)) r_.fail(t.get(key), "unknown place '" + name + "'");
    return name;
  }

  void place(const toml::table& t) {
    r_.only_keys(t, {"name", "room", "pose", "description"}, "[[place]]");
    Place p;
    p.name = r_.name(t, "name", kMaxNameLength);
    unique(w_.places, p.name, t, "place");
    p.room = known_room(t).name;
    p.pose = pose(t, "pose");
    p.description = r_.string_or(t, "description", "");
    spot(t.get("pose"), p.pose.translation(), w_.find_room(p.room), "place '" + p.name + "'");
    w_.places.push_back(std::move(p));
  }

  void link(const toml::table& t) {
    r_.only_keys(t, {"from", "to", "confidence", "bidirectional"}, "[[link]]");
    Link l;
    l.from = known_place(t, "from");
    l.to = known_place(t, "to");
    if (l.from == l.to) r_.fail(t.get("to"), "a link must join two different places");
    l.confidence = r_.number_in_or(t, "confidence", 0.0, 1.0, 0.5);
    if (l.confidence <= 0.0) r_.fail(t.get("confidence"), "'confidence' must be above 0 (and at most 1)");
    l.bidirectional = r_.boolean_or(t, "bidirectional", true);
    for (const Link& o : w_.links)
      if ((o.from == l.from && o.to == l.to) ||
          ((o.bidirectional || l.bidirectional) && o.from == l.to && o.to == l.from))
        r_.fail(&t, "duplicate link between '" + l.from + "' and '" + l.to + "'");
    w_.links.push_back(std::move(l));
  }

  void viewpoint(const toml::table& t) {
    r_.only_keys(t, {"room", "pose"}, "[[viewpoint]]");
    Viewpoint v;
    v.room = known_room(t).name;
    v.pose = pose(t, "pose");
    spot(t.get("pose"), v.pose.translation(), w_.find_room(v.room), "viewpoint");
    w_.viewpoints.push_back(std::move(v));
  }

  void person(const toml::table& t) {
    r_.only_keys(t, {"name", "path", "speed", "radius", "pause", "loop", "patience"},
                 "[[person]]");
    Person p;
    p.name = r_.name(t, "name", kMaxOtherNameLength);
    unique(w_.people, p.name, t, "person");
    const auto pts = points(t, "path", 1);
    for (const auto& q : pts) p.path.push_back(q.first);
    p.speed_mps = r_.number_in_or(t, "speed", 0.01, 5.0, 1.0);
    p.radius_m = r_.number_in_or(t, "radius", 0.05, 1.0, 0.25);
    p.pause_s = r_.number_in_or(t, "pause", 0.0, 3600.0, 0.0);
    p.loop = r_.boolean_or(t, "loop", false);
    p.patience_s = r_.number_in_or(t, "patience", 0.1, 3600.0, 4.0);
    const std::size_t legs = p.loop && pts.size() > 2 ? pts.size() : pts.size() - 1;
    for (std::size_t i = 0; i < legs; ++i) {
      const Segment leg{pts[i].first, pts[(i + 1) % pts.size()].first};
      for (const Segment& s : w_.walls)
        if (segments_intersect(leg, s))
          r_.fail(pts[i].second, "person '" + p.name + "' walks through a wall between " +
                                     at(leg.a) + " and " + at(leg.b));
    }
    w_.people.push_back(std::move(p));
  }

  void task(const toml::table& t) {
    r_.only_keys(t, {"from", "to"}, "[[task]]");
    Task k{known_place(t, "from"), known_place(t, "to")};
    if (k.from == k.to) r_.fail(t.get("to"), "a task must go between two different places");
    for (const Task& o : w_.tasks)
      if (o.from == k.from && o.to == k.to)
        r_.fail(&t, "duplicate task from '" + k.from + "' to '" + k.to + "'");
    w_.tasks.push_back(std::move(k));
  }

  void layout(const toml::table& t) {
    r_.only_keys(t, {"name", "move", "add"}, "[[layout]]");
    Layout l;
    l.name = r_.name(t, "name", kMaxOtherNameLength);
    unique(w_.layouts, l.name, t, "layout");
    std::vector<std::pair<const Furniture*, const toml::node*>> changed;
    for (const toml::table* m : r_.tables(t, "move", false)) {
      r_.only_keys(*m, {"furniture", "pose", "remove"}, "[[layout.move]]");
      FurnitureMove mv;
      mv.furniture = r_.string(*m, "furniture");
      if (std::none_of(w_.furniture.begin(), w_.furniture.end(),
                       [&](const Furniture& f) { return f.name == mv.furniture; }))
        r_.fail(m->get("furniture"), "layout '" + l.name + "' names unknown furniture '" + mv.furniture + "'");
      for (const FurnitureMove& o : l.moves)
        if (o.furniture == mv.furniture)
          r_.fail(m->get("furniture"), "layout '" + l.name + "' moves '" + mv.furniture + "' twice");
      mv.removed = r_.boolean_or(*m, "remove", false);
      if (mv.removed == m->contains("pose"))
        r_.fail(m, "each [[layout.move]] needs either 'pose' or 'remove = true'");
      if (!mv.removed) mv.pose = pose(*m, "pose");
      l.moves.push_back(std::move(mv));
    }
    std::vector<Furniture> all = w_.furniture;
    for (const toml::table* a : r_.tables(t, "add", false)) {
      l.added.push_back(furniture_item(*a, "[[layout.add]]", all));
      all.push_back(l.added.back());
    }
    // Places must stay usable after rearranging: check what this layout put down.
    const std::vector<Furniture> arranged = arranged_furniture(w_, &l);
    const auto moves = r_.tables(t, "move", false);
    const auto adds = r_.tables(t, "add", false);
    for (const Furniture& f : arranged) {
      const toml::node* line = nullptr;
      for (std::size_t i = 0; i < l.moves.size(); ++i)
        if (l.moves[i].furniture == f.name) line = moves[i];
      for (std::size_t i = 0; i < l.added.size(); ++i)
        if (l.added[i].name == f.name) line = adds[i];
      if (!line) continue;
      const auto sides = f.segments();
      const std::vector<Segment> solids(sides.begin(), sides.end());
      for (const Place& p : w_.places)
        if (inside_furniture(f, p.pose.translation()) ||
            clearance(solids, p.pose.translation()) < kSpotClearance_m)
          r_.fail(line, "layout '" + l.name + "' puts '" + f.name + "' within " +
                            num(kSpotClearance_m) + " m of place '" + p.name + "'");
    }
    w_.layouts.push_back(std::move(l));
  }

  // A fault to inject (docs/faults.md): its kind and its keys, as on the command line.
  void fault(const toml::table& t) {
    const std::string kind = r_.string(t, "kind");
    std::vector<FaultParam> params;
    for (const auto& [key, node] : t) {
      if (key.str() == "kind") continue;
      params.push_back({std::string(key.str()), r_.number_value(node, key.str())});
    }
    try {
      w_.faults.push_back(make_fault(kind, params));
    } catch (const std::invalid_argument& e) {
      r_.fail(&t, std::string("[[fault]]: ") + e.what());
    }
  }

  void tour(const toml::table& root) {
    const auto pts = points(root, "tour", 2);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      spot(pts[i].second, pts[i].first, nullptr, "tour point " + std::to_string(i + 1));
      // A leg of no length is reached before it starts: a tour of such legs drives nowhere.
      if (i > 0 && (pts[i].first - pts[i - 1].first).norm() < kMinTourLeg_m)
        r_.fail(pts[i].second, "tour point " + std::to_string(i + 1) + " at " + at(pts[i].first) +
                                   " repeats tour point " + std::to_string(i) +
                                   "; consecutive tour points must be at least " +
                                   num(kMinTourLeg_m) + " m apart");
      w_.tour.push_back(pts[i].first);
    }
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Segment leg{pts[i].first, pts[i + 1].first};
      const double c = corridor_clearance(solids_, leg);
      if (c < kTourHalfWidth_m)
        r_.fail(pts[i + 1].second, "tour leg from " + at(leg.a) + " to " + at(leg.b) + " passes " +
                                       num(c) + " m from a wall, door or furniture; each leg needs a "
                                       "straight corridor at least " + num(2 * kTourHalfWidth_m) +
                                       " m wide");
    }
  }

  hal::io::TomlReader r_;
  std::string base_dir_;
  World w_;
  std::vector<Segment> solids_;  // walls, default furniture and closed doors
};

}  // namespace

World parse_world(std::string_view toml_text, const std::string& source_name,
                  const std::string& base_dir) {
  return Parser(toml_text, source_name, base_dir).run();
}

}  // namespace magellan::hal::sim

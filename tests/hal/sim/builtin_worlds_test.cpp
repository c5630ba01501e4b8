// The built-in worlds: the two modelled on the paper's laboratories (section 3) -- their
// rooms, places, networks, tasks and viewpoints -- and the three test buildings (racks,
// corridor, offices); for all of them the geometry that makes them drivable.
#include <catch2/catch.hpp>

#include <cmath>
#include <deque>
#include <set>
#include <string>
#include <vector>

#include "hal/sim/simulator.hpp"
#include "hal/sim/world.hpp"
#include "hal/sim/world_geometry.hpp"
#include "hal/io/robot_config_file.hpp"

namespace magellan::hal::sim {
namespace {

constexpr double kRobotRadius = 0.2286;

// True when the undirected place network joins every place.
bool network_connected(const World& w) {
  if (w.places.empty()) return true;
  std::vector<int> seen(w.places.size(), 0);
  std::deque<int> todo{0};
  seen[0] = 1;
  while (!todo.empty()) {
    const int i = todo.front();
    todo.pop_front();
    for (const Link& l : w.links) {
      const int a = w.place_index(l.from), b = w.place_index(l.to);
      for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}})
        if (from == i && !seen[static_cast<std::size_t>(to)]) {
          seen[static_cast<std::size_t>(to)] = 1;
          todo.push_back(to);
        }
    }
  }
  return std::count(seen.begin(), seen.end(), 1) == static_cast<long>(w.places.size());
}

// Free-space reachability for the robot's disc on a 5 cm grid: which places can be reached
// from the first place with the given furniture arrangement.
std::vector<bool> reachable_places(const World& w, const std::vector<Furniture>& furniture) {
  const std::vector<Segment> solids = solid_segments(w, furniture);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Segment& s : w.walls)
    for (const Vec2 p : {s.a, s.b}) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  const double cell = 0.05;
  const int nx = static_cast<int>((x1 - x0) / cell) + 1, ny = static_cast<int>((y1 - y0) / cell) + 1;
  const auto centre = [&](int i, int j) { return Vec2{x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell}; };
  const auto index = [&](Vec2 p) {
    return std::pair{static_cast<int>((p.x - x0) / cell), static_cast<int>((p.y - y0) / cell)};
  };
  std::vector<signed char> state(static_cast<std::size_t>(nx * ny), -1);  // -1 unknown, 0 blocked, 2 free
  const auto free_cell = [&](int i, int j) {
    signed char& s = state[static_cast<std::size_t>(j * nx + i)];
    if (s == -1) {
      const Vec2 c = centre(i, j);
      s = (w.room_at(c) && !furniture_at(furniture, c) && clearance(solids, c) >= kRobotRadius) ? 2 : 0;
    }
    return s == 2;
  };
  std::vector<char> seen(state.size(), 0);
  const auto [si, sj] = index(w.places[0].pose.translation());
  std::deque<std::pair<int, int>> todo{{si, sj}};
  seen[static_cast<std::size_t>(sj * nx + si)] = 1;
  while (!todo.empty()) {
    const auto [i, j] = todo.front();
    todo.pop_front();
    for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a >= nx || b >= ny || seen[static_cast<std::size_t>(b * nx + a)]) continue;
      if (!free_cell(a, b)) continue;
      seen[static_cast<std::size_t>(b * nx + a)] = 1;
      todo.push_back({a, b});
    }
  }
  std::vector<bool> out;
  for (const Place& p : w.places) {
    const auto [i, j] = index(p.pose.translation());
    out.push_back(seen[static_cast<std::size_t>(j * nx + i)] != 0);
  }
  return out;
}

std::string room_of(const World& w, const std::string& place) { return w.find_place(place)->room; }

// Checks that hold for every built-in world: rooms fit their grids, viewpoints in their
// rooms, a connected network, places clear and reachable in every layout, straight links
// with room to spare, people clear of the furniture, a tour from the start.
void check_drivable(const World& w, std::size_t min_vp, std::size_t max_vp) {
  for (const Room& r : w.rooms) {
    INFO("room " << r.name);
    const auto n = static_cast<std::size_t>(std::count_if(
        w.viewpoints.begin(), w.viewpoints.end(), [&](const Viewpoint& v) { return v.room == r.name; }));
    CHECK(n >= min_vp);
    CHECK(n <= max_vp);
    CHECK(room_extent_in_frame(r) <= kRoomGridSide_m / 2);
  }
  for (const Viewpoint& v : w.viewpoints) CHECK(w.find_room(v.room)->contains(v.pose.translation()));
  for (const Task& t : w.tasks) {
    CHECK(w.find_place(t.from));
    CHECK(w.find_place(t.to));
  }
  CHECK(network_connected(w));
  // Every place on its room and clear of walls and furniture in every arrangement.
  std::vector<const Layout*> layouts{nullptr};
  for (const Layout& l : w.layouts) layouts.push_back(&l);
  for (const Layout* l : layouts) {
    INFO("layout " << (l ? l->name : "default"));
    const std::vector<Furniture> furniture = arranged_furniture(w, l);
    const std::vector<Segment> solids = solid_segments(w, furniture);
    for (const Place& p : w.places) {
      INFO("place " << p.name);
      CHECK(w.find_room(p.room)->contains(p.pose.translation()));
      CHECK(w.room_at(p.pose.translation()) == w.find_room(p.room));
      CHECK_FALSE(furniture_at(furniture, p.pose.translation()));
      CHECK(clearance(solids, p.pose.translation()) >= 0.3);
    }
    const std::vector<bool> reach = reachable_places(w, furniture);
    for (std::size_t i = 0; i < reach.size(); ++i) {
      INFO("place " << w.places[i].name << " reachable from " << w.places[0].name);
      CHECK(reach[i]);
    }
  }
  // In the taught arrangement every link is a straight drive with room to spare.
  const std::vector<Segment> solids = solid_segments(w, w.furniture);
  for (const Link& l : w.links) {
    INFO("link " << l.from << " - " << l.to);
    const Segment s{w.find_place(l.from)->pose.translation(), w.find_place(l.to)->pose.translation()};
    CHECK(corridor_clearance(solids, s) >= kRobotRadius + 0.1);
  }
  // People walk round the furniture, not through it or through walls.
  for (const Person& p : w.people) {
    INFO("person " << p.name);
    for (std::size_t i = 0; i + 1 < p.path.size(); ++i)
      CHECK(corridor_clearance(solids, {p.path[i], p.path[i + 1]}) >= p.radius_m);
    if (p.loop && p.path.size() > 2)
      CHECK(corridor_clearance(solids, {p.path.back(), p.path.front()}) >= p.radius_m);
  }
  // The tour starts at the start pose.
  REQUIRE(w.tour.size() >= 2);
  CHECK((w.tour.front() - w.start.translation()).norm() < 1e-9);
}

// What the two laboratories have in common besides: three rooms of realistic size, 15 tasks,
// a tour through every room, a place either side of every gateway.
void check_common(const World& w, std::size_t places, std::size_t min_vp, std::size_t max_vp) {
  CHECK(w.rooms.size() == 3);
  CHECK(w.places.size() == places);
  CHECK(w.tasks.size() == 15);
  check_drivable(w, min_vp, max_vp);
  for (const Room& r : w.rooms) {
    INFO("room " << r.name);
    // Realistic sizes: 5 to 15 m across (the paper's rooms fit 50 ft grids).
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const Vec2 v : r.outline) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    CHECK(std::max(x1 - x0, y1 - y0) >= 5.0);
    CHECK(std::max(x1 - x0, y1 - y0) <= 15.0);
  }
  std::set<std::string> toured;
  for (std::size_t i = 0; i + 1 < w.tour.size(); ++i)
    for (double f = 0.0; f <= 1.0; f += 0.05)
      if (const Room* r = w.room_at(w.tour[i] + (w.tour[i + 1] - w.tour[i]) * f)) toured.insert(r->name);
  CHECK(toured.size() == 3);
  // Each link between rooms is a gateway: both places 1 to 1.5 m from where it crosses.
  for (const Link& l : w.links) {
    if (room_of(w, l.from) == room_of(w, l.to)) continue;
    INFO("gateway " << l.from << " - " << l.to);
    const Vec2 a = w.find_place(l.from)->pose.translation(), b = w.find_place(l.to)->pose.translation();
    const Room& ra = *w.find_room(room_of(w, l.from));
    double f = 0.0;
    while (f < 1.0 && ra.contains(a + (b - a) * f)) f += 0.001;
    const Vec2 crossing = a + (b - a) * f;
    CHECK((crossing - a).norm() >= 1.0);
    CHECK((crossing - a).norm() <= 1.5);
    CHECK((b - crossing).norm() >= 1.0);
    CHECK((b - crossing).norm() <= 1.5);
  }
}

TEST_CASE("the built-in worlds are the two laboratories and the three test buildings", "[unit]") {
  CHECK(builtin_world_names() ==
        std::vector<std::string>{"corridor", "ncarai", "offices", "racks", "stanford"});
}

TEST_CASE("ncarai: library, office and lounge in a cycle with six places", "[unit]") {
  const World w = load_world("ncarai");
  CHECK(w.name == "ncarai");
  check_common(w, 6, 4, 6);
  for (const char* r : {"library", "office", "lounge"}) CHECK(w.find_room(r));
  // The 15 tasks are exactly the unordered pairs of the six places.
  std::set<std::pair<std::string, std::string>> pairs;
  for (const Task& t : w.tasks) pairs.insert(std::minmax(t.from, t.to));
  CHECK(pairs.size() == 15);
  // Three gateway links, one for each pair of rooms, and each place beside one gateway.
  std::set<std::pair<std::string, std::string>> gateways;
  for (const Link& l : w.links)
    if (room_of(w, l.from) != room_of(w, l.to)) gateways.insert(std::minmax(room_of(w, l.from), room_of(w, l.to)));
  CHECK(gateways.size() == 3);
  std::set<std::string> gateway_places;
  for (const Link& l : w.links)
    if (room_of(w, l.from) != room_of(w, l.to)) gateway_places.insert({l.from, l.to});
  CHECK(gateway_places.size() == 6);
  // Room frames differ from the world frame, at least one of them turned.
  bool turned = false;
  for (const Room& r : w.rooms) {
    CHECK((r.frame.translation().norm() > 1.0));
    turned = turned || std::abs(r.frame.theta) > 0.1;
  }
  CHECK(turned);
  // A couple of doors, open; few people (the lab was relatively isolated).
  CHECK(w.doors.size() >= 2);
  for (const Door& d : w.doors) CHECK_FALSE(d.closed);
  CHECK(w.people.size() >= 1);
  CHECK(w.people.size() <= 2);
  CHECK(w.furniture.size() >= 12);
}

TEST_CASE("stanford: main lab, lounge and hallway, busy and rearranged", "[unit]") {
  const World w = load_world("stanford");
  CHECK(w.name == "stanford");
  check_common(w, 7, 4, 5);
  const auto places_in = [&](const char* room) {
    return std::count_if(w.places.begin(), w.places.end(), [&](const Place& p) { return p.room == room; });
  };
  CHECK(places_in("hallway") == 2);
  CHECK(places_in("lounge") == 2);
  CHECK(places_in("main_lab") == 3);
  // Tasks mix single-room and multi-room trips.
  const auto single = std::count_if(w.tasks.begin(), w.tasks.end(), [&](const Task& t) {
    return room_of(w, t.from) == room_of(w, t.to);
  });
  CHECK(single >= 3);
  CHECK(15 - single >= 5);
  // Constant traffic: five or more people, some pausing, walking through every room.
  CHECK(w.people.size() >= 5);
  CHECK(std::count_if(w.people.begin(), w.people.end(), [](const Person& p) { return p.pause_s > 0; }) >= 2);
  std::set<std::string> walked;
  for (const Person& p : w.people)
    for (const Vec2 q : p.path)
      if (const Room* r = w.room_at(q)) walked.insert(r->name);
  CHECK(walked.size() == 3);
  // The rearranged layout moves several pieces and adds one.
  const Layout* l = w.find_layout("rearranged");
  REQUIRE(l);
  CHECK(l->moves.size() >= 3);
  CHECK(l->added.size() >= 1);
  const std::vector<Furniture> after = arranged_furniture(w, l);
  int moved = 0;
  for (const Furniture& f : w.furniture)
    for (const Furniture& g : after)
      if (f.name == g.name && !(f.pose == g.pose)) ++moved;
  CHECK(moved >= 3);
}

// Ranges to the laser's reach in 1 degree steps round a pose (headings from the pose's own),
// from the walls, furniture and closed doors only.
std::vector<double> surroundings(const Simulator& sim, const Pose2& p) {
  std::vector<double> r;
  for (int d = 0; d < 360; ++d) r.push_back(sim.cast(p.translation(), p.theta + deg_to_rad(d), 8.0));
  return r;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST_CASE("racks: four identical racks whose six aisle places see the same surroundings", "[unit]") {
  const World w = load_world("racks");
  CHECK(w.name == "racks");
  check_drivable(w, 4, 6);
  CHECK(w.rooms.size() == 3);
  CHECK(w.places.size() == 14);
  CHECK(w.tasks.size() >= 3);
  CHECK(w.people.size() >= 4);
  Simulator sim(w, hal::io::default_robot_config(), SimConfig{}, 1);
  sim.set_people_enabled(false);
  // Every aisle place sees what aisle1_south sees: the south places as they stand, the north
  // places turned half round (each aisle is symmetric under a half turn about its centre).
  const std::vector<double> ref = surroundings(sim, w.find_place("aisle1_south")->pose);
  for (const char* name : {"aisle1_south", "aisle2_south", "aisle3_south", "aisle1_north", "aisle2_north", "aisle3_north"}) {
    INFO("place " << name);
    Pose2 p = w.find_place(name)->pose;
    if (std::string(name).find("north") != std::string::npos) p.theta = wrap_angle(p.theta + kPi);
    CHECK(largest_difference(surroundings(sim, p), ref) < 1e-9);
  }
  // The middle cross-aisle places are half turns of each other too.
  CHECK(largest_difference(surroundings(sim, w.find_place("cross_south_2")->pose),
                           surroundings(sim, w.find_place("cross_north_2")->pose)) < 1e-9);
}

TEST_CASE("corridor: three rooms end to end, an 18 m stretch without a feature, people standing", "[unit]") {
  const World w = load_world("corridor");
  CHECK(w.name == "corridor");
  check_drivable(w, 4, 6);
  CHECK(w.rooms.size() == 3);
  CHECK(w.places.size() == 9);
  CHECK(w.tasks.size() >= 3);
  // Along the centre line between x = 18 and 35.5 the walls are 1.2 m away on both sides
  // wherever one looks straight across: no recess, nothing but a notice board 5 cm proud of
  // the north wall (under half a grid cell).
  Simulator sim(w, hal::io::default_robot_config(), SimConfig{}, 1);
  sim.set_people_enabled(false);
  for (double x = 18.0; x <= 35.5; x += 0.05) {
    INFO("x " << x);
    CHECK(sim.cast({x, 1.2}, kPi / 2, 8.0) == Approx(1.2).margin(0.05));
    CHECK(sim.cast({x, 1.2}, -kPi / 2, 8.0) == Approx(1.2).margin(1e-9));
  }
  // Some people stand still (a path of one point) within 2 m of a place.
  int standing_near_places = 0;
  for (const Person& p : w.people) {
    if (p.path.size() != 1) continue;
    for (const Place& q : w.places)
      if ((q.pose.translation() - p.path[0]).norm() < 2.0) {
        ++standing_near_places;
        break;
      }
  }
  CHECK(standing_near_places >= 2);
}

TEST_CASE("offices: a corridor, eight rooms, two look-alike offices, 1 m doorways, 15 tasks", "[unit]") {
  const World w = load_world("offices");
  CHECK(w.name == "offices");
  check_drivable(w, 3, 5);
  CHECK(w.rooms.size() == 8);
  CHECK(w.places.size() == 15);
  CHECK(w.tasks.size() == 15);
  // Doorways as narrow as the format's documented minimum, 1 m, none narrower.
  double narrowest = 1e9;
  for (const Door& d : w.doors) narrowest = std::min(narrowest, d.span.length());
  CHECK(narrowest == Approx(1.0));
  // office_b holds office_a's furniture 5 m east, and one piece more.
  int twins = 0, office_b = 0;
  for (const Furniture& f : w.furniture) {
    if (f.name.rfind("office_b_", 0) == 0) ++office_b;
    if (f.name.rfind("office_a_", 0) != 0) continue;
    const Furniture* g = nullptr;
    for (const Furniture& h : w.furniture)
      if (h.name == "office_b_" + f.name.substr(9)) g = &h;
    REQUIRE(g);
    CHECK(g->pose.x == Approx(f.pose.x + 5.0));
    CHECK(g->pose.y == Approx(f.pose.y));
    CHECK(g->pose.theta == Approx(f.pose.theta));
    CHECK(g->length_m == f.length_m);
    CHECK(g->width_m == f.width_m);
    ++twins;
  }
  CHECK(twins >= 4);
  CHECK(office_b == twins + 1);
  // People walk the corridor.
  int in_corridor = 0;
  for (const Person& p : w.people) {
    const Room* r = w.room_at(p.path[0]);
    in_corridor += r && r->name.rfind("corridor", 0) == 0;
  }
  CHECK(in_corridor >= 2);
}

}  // namespace
}  // namespace magellan::hal::sim

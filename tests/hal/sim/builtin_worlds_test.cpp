// The two built-in worlds modelled on the paper's laboratories (section 3): their rooms,
// places, networks, tasks and viewpoints, and the geometry that makes them drivable.
#include <catch2/catch.hpp>

#include <cmath>
#include <deque>
#include <set>
#include <string>
#include <vector>

#include "hal/sim/world.hpp"
#include "hal/sim/world_geometry.hpp"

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

// Checks that hold for both worlds.
void check_common(const World& w, std::size_t places, std::size_t min_vp, std::size_t max_vp) {
  CHECK(w.rooms.size() == 3);
  CHECK(w.places.size() == places);
  CHECK(w.tasks.size() == 15);
  for (const Room& r : w.rooms) {
    INFO("room " << r.name);
    const auto n = static_cast<std::size_t>(std::count_if(
        w.viewpoints.begin(), w.viewpoints.end(), [&](const Viewpoint& v) { return v.room == r.name; }));
    CHECK(n >= min_vp);
    CHECK(n <= max_vp);
    CHECK(room_extent_in_frame(r) <= kRoomGridSide_m / 2);
    // Realistic sizes: 5 to 15 m across (the paper's rooms fit 50 ft grids).
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const Vec2 v : r.outline) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    CHECK(std::max(x1 - x0, y1 - y0) >= 5.0);
    CHECK(std::max(x1 - x0, y1 - y0) <= 15.0);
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
  // The tour starts at the start pose and visits every room.
  REQUIRE(w.tour.size() >= 2);
  CHECK((w.tour.front() - w.start.translation()).norm() < 1e-9);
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

TEST_CASE("the built-in worlds are ncarai and stanford", "[unit]") {
  CHECK(builtin_world_names() == std::vector<std::string>{"ncarai", "stanford"});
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

}  // namespace
}  // namespace magellan::hal::sim

// Maps the controller accepts, built from records instead of taught (a teach takes seconds;
// these take microseconds): two rooms with a transform, three places, links; every grid,
// pose and confidence a function of a version number, and the place set changing with its
// parity, so two versions never look alike. For tests that write, damage and reload maps.
#pragma once

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/rng.hpp"
#include "storage/controller_map.hpp"
#include "storage/records.hpp"

namespace magellan::test {

// Cells within the controller's clamping bounds, from the seed.
inline std::vector<std::int16_t> controller_cells(std::uint64_t seed) {
  const controller::grid::EvidenceGridOptions g;
  hal::Rng rng(seed);
  std::vector<std::int16_t> cells(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
  for (auto& c : cells)
    c = static_cast<std::int16_t>(rng.below(4) == 0 ? 0 : g.min_log_odds + static_cast<int>(rng.below(
                                                              static_cast<std::uint64_t>(g.max_log_odds - g.min_log_odds + 1))));
  return cells;
}

inline storage::GridRecord controller_grid(const char* kind, std::uint64_t seed, const hal::Pose2& origin = {}) {
  const controller::grid::EvidenceGridOptions g;
  storage::GridRecord r;
  r.kind = kind;
  r.width = g.width;
  r.height = g.height;
  r.resolution_m = g.resolution_m;
  r.origin = origin;
  r.prior = 0.5;
  r.cells = controller_cells(seed);
  return r;
}

inline storage::MapRecord synthetic_map(int version) {
  const auto v = static_cast<std::uint64_t>(version);
  const double d = 0.01 * (version % 50);
  storage::MapRecord m;
  m.rooms.push_back({"east", "", controller_grid("room", 1000 + 2 * v)});
  m.rooms.push_back({"west", "", controller_grid("room", 1001 + 2 * v)});
  const std::string third = version % 2 ? "d" : "c";
  const hal::Pose2 pa{1.0 + d, 0.5, 0.1}, pb{-1.5, 2.0 - d, -2.0}, pc{0.25 * (version % 7), -3.0, 3.0};
  m.places.push_back({"a", "east", pa, controller_grid("place", 5000 + 3 * v, pa)});
  m.places.push_back({"b", "west", pb, controller_grid("place", 5001 + 3 * v, pb)});
  m.places.push_back({third, "east", pc, controller_grid("place", 5002 + 3 * v, pc)});
  m.transforms.push_back({"east", "west", {6.0 + d, 0.5, 0.25}});
  return m;
}

inline std::vector<storage::LinkRecord> synthetic_links(int version) {
  const std::string third = version % 2 ? "d" : "c";
  return {{"a", "b", 0.5 + 0.004 * (version % 100), 0, 0}, {"b", "a", 0.9, 0, 0}, {"a", third, 0.7, 0, 0}};
}

inline std::unique_ptr<controller::core::Controller> new_controller() {
  return std::make_unique<controller::core::Controller>(hal::io::default_robot_config(),
                                                        controller::core::ControllerOptions{});
}

// A controller whose map is the record (its load step).
inline std::unique_ptr<controller::core::Controller> controller_with(const storage::MapRecord& m,
                                                                     const std::vector<storage::LinkRecord>& links) {
  auto ctl = new_controller();
  ctl->load([&](controller::map::WorldMap& map) { storage::load_map(m, links, map); });
  return ctl;
}

// The map and links as text a test can compare: what the store holds, in name order, with the
// default frames filled in. Two maps with the same fingerprint hold the same rows.
inline std::string fingerprint(storage::MapRecord m, std::vector<storage::LinkRecord> links) {
  auto by_name = [](const auto& a, const auto& b) { return a.name < b.name; };
  std::sort(m.rooms.begin(), m.rooms.end(), by_name);
  std::sort(m.places.begin(), m.places.end(), by_name);
  std::sort(links.begin(), links.end(), [](const auto& a, const auto& b) { return a.from + a.to < b.from + b.to; });
  std::ostringstream s;
  s.precision(17);
  auto grid = [&](const storage::GridRecord& g) {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::int16_t c : g.cells) h = (h ^ static_cast<std::uint16_t>(c)) * 1099511628211ull;
    s << g.kind << ' ' << g.width << 'x' << g.height << ' ' << g.origin.x << ',' << g.origin.y << ','
      << g.origin.theta << " cells " << h << '\n';
  };
  for (const auto& r : m.rooms) {
    s << "room " << r.name << ' ' << (r.frame.empty() ? "room/" + r.name : r.frame) << ' ';
    grid(r.grid);
  }
  for (const auto& p : m.places) {
    s << "place " << p.name << ' ' << p.room << ' ' << p.pose_in_room.x << ',' << p.pose_in_room.y << ','
      << p.pose_in_room.theta << ' ';
    grid(p.grid);
  }
  for (const auto& t : m.transforms)
    s << "transform " << t.from << ' ' << t.to << ' ' << t.from_to.x << ',' << t.from_to.y << ','
      << t.from_to.theta << '\n';
  for (const auto& l : links) s << "link " << l.from << ' ' << l.to << ' ' << l.confidence << '\n';
  return s.str();
}

// What host::save_taught_map and a replacing teach write for this controller's map.
inline std::string stored_fingerprint(const controller::core::Controller& ctl) {
  return fingerprint(storage::to_record(ctl.map()), storage::links_of(ctl.map()));
}

}  // namespace magellan::test

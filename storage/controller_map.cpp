#include "storage/controller_map.hpp"

#include <cmath>
#include <stdexcept>

#include "hal/io/text_format.hpp"

namespace magellan::storage {

namespace cg = controller::grid;
namespace cm = controller::map;

GridRecord to_record(const cg::EvidenceGrid& grid, const char* kind, const hal::Pose2& origin) {
  GridRecord r;
  r.kind = kind;
  r.width = grid.width();
  r.height = grid.height();
  r.resolution_m = grid.resolution();
  r.origin = origin;
  r.prior = cg::probability_from_log_odds(grid.prior());
  r.cells.assign(grid.data(), grid.data() + grid.cell_count());
  return r;
}

void load_grid(const GridRecord& r, cg::EvidenceGrid& grid, const std::string& what) {
  if (r.width != grid.width() || r.height != grid.height() ||
      std::abs(r.resolution_m - grid.resolution()) > 1e-9)
    throw std::invalid_argument(what + ": stored grid is " + std::to_string(r.width) + " x " +
                                std::to_string(r.height) + " cells at " +
                                std::to_string(r.resolution_m) + " m; the controller uses " +
                                std::to_string(grid.width()) + " x " + std::to_string(grid.height()) +
                                " at " + std::to_string(grid.resolution()) + " m");
  if (r.cells.size() != static_cast<std::size_t>(grid.cell_count()))
    throw std::invalid_argument(what + ": stored grid has the wrong number of cells");
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) grid.set_log_odds(x, y, r.cells[static_cast<std::size_t>(y * r.width + x)]);
}

std::string controller_grid_problem(const GridRecord& r, const cg::EvidenceGridOptions& o, bool centred) {
  using hal::io::short_number;
  if (r.width != o.width || r.height != o.height || !(std::abs(r.resolution_m - o.resolution_m) <= 1e-9))
    return "the grid is " + std::to_string(r.width) + " x " + std::to_string(r.height) + " cells at " +
           short_number(r.resolution_m) + " m; the controller's grids are " + std::to_string(o.width) +
           " x " + std::to_string(o.height) + " cells at " + short_number(o.resolution_m) + " m";
  const double prior = cg::probability_from_log_odds(o.prior_log_odds);
  if (!(std::abs(r.prior - prior) <= 1e-9))
    return "the grid's prior is " + short_number(r.prior) + "; the controller's is " + short_number(prior);
  // The controller keeps a room grid centred on the room's frame and ignores a stored origin,
  // so an offset one would be used in the wrong place.
  if (centred && !(std::hypot(r.origin.x, r.origin.y) <= 1e-6 && std::abs(r.origin.theta) <= 1e-9))
    return "the grid is centred at (" + short_number(r.origin.x) + ", " + short_number(r.origin.y) +
           ") m turned " + short_number(hal::rad_to_deg(r.origin.theta)) +
           " deg in the room's frame; the controller's room grids are centred on the frame, unturned";
  for (const std::int16_t c : r.cells)
    if (c < o.min_log_odds || c > o.max_log_odds)
      return "a cell holds log-odds " + std::to_string(c) + ", outside the controller's clamping bounds " +
             std::to_string(o.min_log_odds) + " to " + std::to_string(o.max_log_odds);
  return {};
}

MapRecord to_record(const cm::WorldMap& map) {
  MapRecord m;
  for (const cm::RoomId i : cm::rooms(map)) {
    const cm::Room& room = map.room(i);
    m.rooms.push_back(RoomRecord{std::string(room.name.view()), "", to_record(room.grid, "room", {})});
  }
  for (const cm::PlaceId i : cm::places(map)) {
    const cm::Place& p = map.place(i);
    m.places.push_back(PlaceRecord{std::string(p.name.view()), std::string(map.room(p.room).name.view()),
                                   p.pose_in_room, to_record(p.grid, "place", p.pose_in_room)});
  }
  for (const cm::RoomId a : cm::rooms(map))
    for (const cm::RoomId b : cm::rooms(map))
      if (a < b)
        if (const auto t = map.room_transform(a, b))
          // The controller keeps the map a -> b of coordinates; storage keeps the pose of b's
          // frame in a's frame, which maps b coordinates into a: the inverse.
          m.transforms.push_back(RoomTransform{std::string(map.room(a).name.view()),
                                               std::string(map.room(b).name.view()), t->inverse()});
  return m;
}

std::vector<LinkRecord> links_of(const cm::WorldMap& map) {
  std::vector<LinkRecord> out;
  for (const cm::LinkId i : cm::links(map)) {
    const cm::Link& l = map.link(i);
    out.push_back(LinkRecord{std::string(map.place(l.from).name.view()),
                             std::string(map.place(l.to).name.view()), l.confidence, l.successes,
                             l.failures});
  }
  return out;
}

void load_map(const MapRecord& m, const std::vector<LinkRecord>& links, cm::WorldMap& map) {
  cm::Refusal why = cm::Refusal::kNone;
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what + ": " + cm::to_string(why));
  };
  for (const RoomRecord& r : m.rooms) {
    const cm::RoomId i = map.add_room(r.name, &why);
    need(i.valid(), "room '" + r.name + "'");
    if (const std::string p = controller_grid_problem(r.grid, map.room(i).grid.options(), true); !p.empty())
      throw std::invalid_argument("room '" + r.name + "': " + p);
    load_grid(r.grid, map.room(i).grid, "room '" + r.name + "'");
    map.room(i).mapped = map.room(i).grid.count(cg::CellState::kOccupied) > 0;
  }
  for (const PlaceRecord& p : m.places) {
    const cm::PlaceId i = map.add_place(p.name, map.find_room(p.room), p.pose_in_room, &why);
    need(i.valid(), "place '" + p.name + "'");
    load_grid(p.grid, map.place(i).grid, "place '" + p.name + "'");
  }
  for (const RoomTransform& t : m.transforms)
    need(map.set_room_transform(map.find_room(t.from), map.find_room(t.to), t.from_to.inverse(), &why),
         "transform " + t.from + " -> " + t.to);
  for (const LinkRecord& l : links) {
    const cm::LinkId i = map.add_link(map.find_place(l.from), map.find_place(l.to), l.confidence, &why);
    need(i.valid(), "link " + l.from + " -> " + l.to);
    map.link(i).successes = l.successes;
    map.link(i).failures = l.failures;
  }
}

PlaceSimilarity similarity_of(const cm::WorldMap& map, cm::PlaceId place) {
  const cm::Place& p = map.place(place);
  PlaceSimilarity out{std::string(p.name.view()), p.similarity_complete, {}};
  for (int i = 0; i < p.similar_count; ++i) {
    const cm::Similarity& s = p.similar[static_cast<std::size_t>(i)];
    out.similar.push_back(SimilarityRecord{out.place, std::string(map.place(s.other).name.view()), s.score,
                                           s.self_score, s.known, s.transform});
  }
  return out;
}

void load_similarity(const std::vector<PlaceSimilarity>& stored, cm::WorldMap& map) {
  for (const PlaceSimilarity& ps : stored) {
    const cm::PlaceId p = map.find_place(ps.place);
    if (!p.valid()) throw std::invalid_argument("similarity of place '" + ps.place + "': no such place");
    map.clear_similarity(p);
    for (const SimilarityRecord& r : ps.similar) {
      const cm::PlaceId o = map.find_place(r.other);
      if (!o.valid()) throw std::invalid_argument("similarity of place '" + ps.place + "' to '" + r.other + "': no such place");
      map.set_similarity(p, cm::Similarity{o, r.score, r.self_score, r.known, r.transform});
    }
    // A stored list holds at most what the map keeps; a longer one was not complete for it.
    map.set_similarity_complete(p, ps.complete);
  }
}

}  // namespace magellan::storage

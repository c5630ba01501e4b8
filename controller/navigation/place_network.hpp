// The adaptive place network (paper 2.5): the links of the WorldMap, each with a confidence in
// (0, 1] that it can be traversed, a planner over them and the rule that learns from every
// traversal. The paper's planner is Dijkstra with a link's cost inversely proportional to
// its confidence; distance may be added (an option, off by default).
//
// The update rule (docs/navigation.md gives the reasons for each constant):
//   success  c <- c + success_gain * (1 - c)
//   failure  c <- max(min_confidence, c * failure_factor)
//   recovery a link below recovery_level moves towards it with time,
//            c <- level - (level - c) * exp(-dt / recovery_time_s),
//            and a success on a link sharing one of its places moves it by neighbour_gain of
//            the way: a door that was closed and is open again is tried again in time.
// Every change is returned as a LinkChange for the caller to report.
//
// All memory is reserved at construction (max_places, max_links); planning and updating
// allocate nothing and run inside the tick.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "controller/base/fixed_vector.hpp"
#include "controller/base/ids.hpp"
#include "controller/base/option_check.hpp"
#include "controller/map/world_map.hpp"

namespace magellan::controller::navigation {

using base::LinkId;
using base::PlaceId;

struct NetworkOptions {
  // Share of the way to 1 a success moves a link's confidence: three successes take a link
  // taught at 0.5 to 0.83, so trusted links settle near 1 without a single trip deciding.
  double success_gain = 0.3;
  // Factor a failure multiplies the confidence by: from 0.5, one failure leaves 0.25 (cost 4,
  // still cheaper than a detour of three or more links), three leave 0.0625 (cost 16) and
  // the planner goes round. One transient failure (a person in a doorway) is not enough.
  double failure_factor = 0.5;
  // Floor of the confidence: it stays in (0, 1] and a link is never forgotten.
  double min_confidence = 0.02;
  // Level a failed link recovers towards, and the time constant of the recovery (simulated
  // or robot time): a link abandoned at 0.0625 comes back to 0.2 (cost 5, a detour of well
  // trusted links) in 0.38 * recovery_time_s, about 23 minutes: several trips, so a door
  // that stays closed is tried again only now and then, while between the failures of one
  // trip (a minute or two) it recovers by a few hundredths, too little to keep it in use.
  double recovery_level = 0.5;
  double recovery_time_s = 3600.0;
  // Share of the way to recovery_level that a success on a link sharing a place moves a
  // failed link: travel nearby that works is weak evidence that the surroundings are open
  // (0.02: about 0.01 per success at the floor, a tenth of the time recovery per trip).
  double neighbour_gain = 0.02;
  // Smallest recovery reported as a change (smaller ones wait until they add up).
  double recovery_step = 0.01;
  // Added cost per metre of a link's length (0: the paper's 1 / confidence alone).
  double distance_weight_per_m = 0.0;
};

void check(const NetworkOptions& o, const base::OptionCheck& c);

enum class ChangeReason : std::uint8_t { kSuccess, kFailure, kRecovery };
const char* to_string(ChangeReason r);

struct LinkChange {
  LinkId link;
  double before = 0.0;
  double after = 0.0;
  ChangeReason reason = ChangeReason::kSuccess;
};

// A planned route: the links in order from the start place to the goal.
struct Route {
  static constexpr int kMaxLinks = 24;  // longest route carried in an event
  int count = 0;
  double cost = 0.0;
  LinkId links[kMaxLinks] = {};
};

class PlaceNetwork {
 public:
  PlaceNetwork(const NetworkOptions& options, int max_places, int max_links);

  // The cheapest route from `from` to `to` over the map's links (cost 1/confidence plus the
  // distance term); false when there is none or it has more than Route::kMaxLinks links.
  bool plan(const map::WorldMap& m, PlaceId from, PlaceId to, Route* out);

  // Outcome of a traversal of `link` at time now_us: the link's change first, then any
  // neighbour recoveries (at most `room` changes are written to out). Returns the count.
  int record(map::WorldMap& m, LinkId link, bool success, std::uint64_t now_us, LinkChange* out, int room);
  // Recovery with time of every failed link up to now_us; reported changes go to out.
  int recover(map::WorldMap& m, std::uint64_t now_us, LinkChange* out, int room);

  // The cost the planner gives a link now.
  double cost(const map::WorldMap& m, LinkId link) const;
  // A link's length in metres (its places through the room transforms; 0 when unknown).
  static double length_m(const map::WorldMap& m, LinkId link);

  const NetworkOptions& options() const { return opt_; }
  std::uint64_t state_hash() const;

 private:
  void build_adjacency(const map::WorldMap& m);
  double recovered(double c, double dt_s) const;

  NetworkOptions opt_;
  base::FixedVector<int> head_;                // first adjacency slot per place (+1 end)
  base::FixedVector<int> adjacency_;           // link slots grouped by from-place
  base::FixedVector<double> dist_;
  base::FixedVector<int> via_;                 // link slot into each place (-1 none)
  base::FixedVector<std::pair<double, int>> heap_;
  base::FixedVector<std::uint64_t> last_us_;   // per link: when its confidence was last set
};

}  // namespace magellan::controller::navigation

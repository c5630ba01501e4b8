// Look-alike places as teaching measured them, for reports: groups of places joined by pairs
// more alike than a threshold (map::Similarity::distinctness, either way).
#pragma once

#include <string>
#include <vector>

#include "controller/map/world_map.hpp"

namespace magellan::host {

struct LookAlikePair {
  std::string a, b;
  double distinctness = 1.0;  // the smaller of a's from b and b's from a
};

// Every pair of places more alike than `threshold`, most alike first.
std::vector<LookAlikePair> look_alike_pairs(const controller::map::WorldMap& map, double threshold);
// The pairs' connected groups (places in teaching order within a group).
std::vector<std::vector<std::string>> look_alike_groups(const controller::map::WorldMap& map, double threshold);

}  // namespace magellan::host

#include "host/look_alikes.hpp"

#include <algorithm>
#include <numeric>

namespace magellan::host {

namespace cm = controller::map;

namespace {
double distinctness(const cm::WorldMap& map, cm::PlaceId a, cm::PlaceId b) {
  double d = 1.0;
  if (const cm::Similarity* s = map.place(a).similarity_to(b)) d = std::min(d, s->distinctness());
  if (const cm::Similarity* s = map.place(b).similarity_to(a)) d = std::min(d, s->distinctness());
  return d;
}
}  // namespace

std::vector<LookAlikePair> look_alike_pairs(const cm::WorldMap& map, double threshold) {
  std::vector<LookAlikePair> out;
  for (const cm::PlaceId a : cm::places(map))
    for (const cm::PlaceId b : cm::places(map)) {
      if (!(a < b)) continue;
      const double d = distinctness(map, a, b);
      if (d < threshold)
        out.push_back({std::string(map.place(a).name.view()), std::string(map.place(b).name.view()), d});
    }
  std::sort(out.begin(), out.end(), [](const LookAlikePair& x, const LookAlikePair& y) {
    return x.distinctness != y.distinctness ? x.distinctness < y.distinctness : x.a + x.b < y.a + y.b;
  });
  return out;
}

std::vector<std::vector<std::string>> look_alike_groups(const cm::WorldMap& map, double threshold) {
  const int n = map.place_count();
  std::vector<int> root(static_cast<std::size_t>(n));
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int i) {
    while (root[static_cast<std::size_t>(i)] != i) i = root[static_cast<std::size_t>(i)];
    return i;
  };
  for (const cm::PlaceId a : cm::places(map))
    for (const cm::PlaceId b : cm::places(map))
      if (a < b && distinctness(map, a, b) < threshold) root[static_cast<std::size_t>(find(b.value))] = find(a.value);
  std::vector<std::vector<std::string>> groups;
  std::vector<int> group_of(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    bool alone = true;
    for (int j = 0; j < n && alone; ++j) alone = j == i || find(j) != r;
    if (alone) continue;
    int& g = group_of[static_cast<std::size_t>(r)];
    if (g < 0) {
      g = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(g)].emplace_back(map.place(cm::PlaceId(i)).name.view());
  }
  return groups;
}

}  // namespace magellan::host

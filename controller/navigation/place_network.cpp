#include "controller/navigation/place_network.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "hal/word_hash.hpp"

namespace magellan::controller::navigation {

void check(const NetworkOptions& o, const base::OptionCheck& c) {
  c.range("success_gain", o.success_gain, 0.0, 1.0);
  c.range("failure_factor", o.failure_factor, 0.01, 1.0);
  c.range("min_confidence", o.min_confidence, 1e-6, 1.0);
  c.range("recovery_level", o.recovery_level, o.min_confidence, 1.0);
  c.range("recovery_time_s", o.recovery_time_s, 1.0, 1e9);
  c.range("neighbour_gain", o.neighbour_gain, 0.0, 1.0);
  c.range("recovery_step", o.recovery_step, 1e-6, 1.0);
  c.range("distance_weight_per_m", o.distance_weight_per_m, 0.0, 1e3);
}

const char* to_string(ChangeReason r) {
  switch (r) {
    case ChangeReason::kSuccess: return "success";
    case ChangeReason::kFailure: return "failure";
    case ChangeReason::kRecovery: return "recovery";
  }
  return "?";
}

PlaceNetwork::PlaceNetwork(const NetworkOptions& options, int max_places, int max_links)
    : opt_(base::validate(options, "navigation option network")),
      head_(static_cast<std::size_t>(max_places) + 1),
      adjacency_(static_cast<std::size_t>(max_links)),
      dist_(static_cast<std::size_t>(max_places)),
      via_(static_cast<std::size_t>(max_places)),
      heap_(static_cast<std::size_t>(max_links) + 1),
      last_us_(static_cast<std::size_t>(max_links)) {
  last_us_.assign(last_us_.capacity(), 0);
}

double PlaceNetwork::length_m(const map::WorldMap& m, LinkId link) {
  const map::Link& l = m.link(link);
  const map::Place& a = m.place(l.from);
  const map::Place& b = m.place(l.to);
  const auto t = m.transform_between(b.room, a.room);
  if (!t) return 0.0;
  return (a.pose_in_room.translation() - t->apply(b.pose_in_room.translation())).norm();
}

double PlaceNetwork::cost(const map::WorldMap& m, LinkId link) const {
  double c = 1.0 / m.link(link).confidence;
  if (opt_.distance_weight_per_m > 0.0) c += opt_.distance_weight_per_m * length_m(m, link);
  return c;
}

void PlaceNetwork::build_adjacency(const map::WorldMap& m) {
  // Counting sort of the link slots by their from-place.
  const int places = m.place_count();
  head_.assign(static_cast<std::size_t>(places) + 1, 0);
  for (const LinkId l : map::links(m)) ++head_[m.link(l).from.slot() + 1];
  for (int p = 0; p < places; ++p) head_[static_cast<std::size_t>(p) + 1] += head_[static_cast<std::size_t>(p)];
  adjacency_.assign(static_cast<std::size_t>(m.link_count()), 0);
  // via_ as the fill cursor per place.
  via_.assign(static_cast<std::size_t>(places), 0);
  for (const LinkId l : map::links(m)) {
    const unsigned f = m.link(l).from.slot();
    adjacency_[static_cast<std::size_t>(head_[f] + via_[f]++)] = l.value;
  }
}

bool PlaceNetwork::plan(const map::WorldMap& m, PlaceId from, PlaceId to, Route* out) {
  out->count = 0;
  out->cost = 0.0;
  if (!from.valid() || !to.valid() || from.value >= m.place_count() || to.value >= m.place_count()) return false;
  build_adjacency(m);
  const std::size_t places = static_cast<std::size_t>(m.place_count());
  dist_.assign(places, std::numeric_limits<double>::infinity());
  via_.assign(places, -1);
  heap_.clear();
  dist_[from.slot()] = 0.0;
  heap_.push_back({0.0, from.value});
  const auto cmp = std::greater<std::pair<double, int>>{};
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto [d, p] = heap_.back();
    heap_.pop_back();
    if (d > dist_[static_cast<std::size_t>(p)]) continue;  // a stale entry
    if (p == to.value) break;
    for (int k = head_[static_cast<std::size_t>(p)]; k < head_[static_cast<std::size_t>(p) + 1]; ++k) {
      const LinkId l(adjacency_[static_cast<std::size_t>(k)]);
      const std::size_t q = m.link(l).to.slot();
      const double nd = d + cost(m, l);
      // Ties go to the lower link slot, so the answer does not depend on the heap's order.
      if (nd < dist_[q] || (nd == dist_[q] && via_[q] > l.value)) {
        dist_[q] = nd;
        via_[q] = l.value;
        if (heap_.push_back({nd, static_cast<int>(q)})) std::push_heap(heap_.begin(), heap_.end(), cmp);
      }
    }
  }
  if (!std::isfinite(dist_[to.slot()])) return false;
  int n = 0;
  for (PlaceId p = to; p != from; p = m.link(LinkId(via_[p.slot()])).from)
    if (++n > Route::kMaxLinks) return false;
  out->count = n;
  out->cost = dist_[to.slot()];
  for (PlaceId p = to; p != from; p = m.link(LinkId(via_[p.slot()])).from) out->links[--n] = LinkId(via_[p.slot()]);
  return true;
}

double PlaceNetwork::recovered(double c, double dt_s) const {
  if (c >= opt_.recovery_level || dt_s <= 0.0) return c;
  return opt_.recovery_level - (opt_.recovery_level - c) * std::exp(-dt_s / opt_.recovery_time_s);
}

int PlaceNetwork::record(map::WorldMap& m, LinkId link, bool success, std::uint64_t now_us,
                         LinkChange* out, int room) {
  int n = 0;
  map::Link& l = m.link(link);
  LinkChange ch{link, l.confidence, l.confidence, success ? ChangeReason::kSuccess : ChangeReason::kFailure};
  if (success) {
    ch.after = std::min(1.0, l.confidence + opt_.success_gain * (1.0 - l.confidence));
    ++l.successes;
  } else {
    ch.after = std::clamp(l.confidence * opt_.failure_factor, opt_.min_confidence, 1.0);
    ++l.failures;
  }
  l.confidence = ch.after;
  last_us_[link.slot()] = now_us;
  if (n < room) out[n++] = ch;
  if (!success || opt_.neighbour_gain <= 0.0) return n;
  // A success nearby: failed links sharing a place with this one move towards recovery.
  for (const LinkId o : map::links(m)) {
    map::Link& k = m.link(o);
    if (o == link || k.failures == 0 || k.confidence >= opt_.recovery_level) continue;
    if (k.from != l.from && k.from != l.to && k.to != l.from && k.to != l.to) continue;
    const double after = k.confidence + opt_.neighbour_gain * (opt_.recovery_level - k.confidence);
    if (n < room) out[n++] = {o, k.confidence, after, ChangeReason::kRecovery};
    k.confidence = after;
  }
  return n;
}

int PlaceNetwork::recover(map::WorldMap& m, std::uint64_t now_us, LinkChange* out, int room) {
  int n = 0;
  for (const LinkId o : map::links(m)) {
    map::Link& k = m.link(o);
    std::uint64_t& since = last_us_[o.slot()];
    if (k.confidence >= opt_.recovery_level || k.failures == 0) continue;
    if (since == 0 || now_us <= since) {
      if (since == 0) since = now_us;  // a failure from a stored map: recovery starts now
      continue;
    }
    const double after = recovered(k.confidence, static_cast<double>(now_us - since) * 1e-6);
    if (after - k.confidence < opt_.recovery_step || n >= room) continue;
    out[n++] = {o, k.confidence, after, ChangeReason::kRecovery};
    k.confidence = after;
    since = now_us;
  }
  return n;
}

std::uint64_t PlaceNetwork::state_hash() const {
  hal::WordHash w;
  for (const auto t : last_us_) w.add(t);
  return w.value();
}

}  // namespace magellan::controller::navigation

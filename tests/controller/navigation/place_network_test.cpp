// The place network (paper 2.5): Dijkstra over 1 / confidence, and the update rule --
// success, failure, the floor, abandoning a blocked link after a few failures but not after
// one, recovery with time and with successes nearby.
#include <catch2/catch.hpp>
#include <cmath>

#include "controller/map/world_map.hpp"
#include "controller/navigation/place_network.hpp"

namespace magellan::controller::navigation {
namespace {

using Catch::WithinAbs;

// A ring of places a - b - c - d - a in one room, 2 m apart, and links both ways.
struct Ring {
  map::WorldMap m{map::MapCapacity{2, 8, 32}, grid::EvidenceGridOptions{}, grid::EvidenceGridOptions{}, 11};
  PlaceId a, b, c, d;
  Ring() {
    map::Refusal why = map::Refusal::kNone;
    const base::RoomId room = m.add_room("room", &why);
    a = m.add_place("a", room, {0, 0, 0}, &why);
    b = m.add_place("b", room, {2, 0, 0}, &why);
    c = m.add_place("c", room, {2, 2, 0}, &why);
    d = m.add_place("d", room, {0, 2, 0}, &why);
    for (auto [x, y] : {std::pair{a, b}, {b, c}, {c, d}, {d, a}}) {
      m.add_link(x, y, 0.5, &why);
      m.add_link(y, x, 0.5, &why);
    }
  }
  LinkId link(PlaceId x, PlaceId y) const { return m.find_link(x, y); }
};

TEST_CASE("Dijkstra takes the route of least 1 / confidence", "[unit]") {
  Ring r;
  PlaceNetwork net({}, 8, 32);
  Route route;
  REQUIRE(net.plan(r.m, r.a, r.b, &route));
  REQUIRE(route.count == 1);
  CHECK(route.links[0] == r.link(r.a, r.b));
  CHECK_THAT(route.cost, WithinAbs(2.0, 1e-9));
  // A weak direct link: the three-link detour (cost 6) beats 1 / 0.1 = 10.
  r.m.link(r.link(r.a, r.b)).confidence = 0.1;
  REQUIRE(net.plan(r.m, r.a, r.b, &route));
  REQUIRE(route.count == 3);
  CHECK(route.links[0] == r.link(r.a, r.d));
  CHECK(route.links[2] == r.link(r.c, r.b));
  CHECK_THAT(route.cost, WithinAbs(6.0, 1e-9));
  // No route: a place without links.
  map::Refusal why = map::Refusal::kNone;
  const PlaceId lonely = r.m.add_place("e", base::RoomId(0), {5, 5, 0}, &why);
  CHECK_FALSE(net.plan(r.m, r.a, lonely, &route));
  CHECK(route.count == 0);
}

TEST_CASE("the distance option adds length to the cost", "[unit]") {
  Ring r;
  NetworkOptions o;
  o.distance_weight_per_m = 1.0;
  PlaceNetwork net(o, 8, 32);
  Route route;
  REQUIRE(net.plan(r.m, r.a, r.c, &route));
  CHECK_THAT(route.cost, WithinAbs(2 * (2.0 + 2.0), 1e-9));
  CHECK_THAT(PlaceNetwork::length_m(r.m, r.link(r.a, r.b)), WithinAbs(2.0, 1e-9));
}

TEST_CASE("success raises and failure lowers, both staying above 0 and at most 1", "[unit]") {
  Ring r;
  PlaceNetwork net({}, 8, 32);
  LinkChange ch[16];
  const LinkId ab = r.link(r.a, r.b);
  REQUIRE(net.record(r.m, ab, true, 1'000'000, ch, 16) == 1);
  CHECK(ch[0].reason == ChangeReason::kSuccess);
  CHECK_THAT(ch[0].before, WithinAbs(0.5, 1e-12));
  CHECK_THAT(ch[0].after, WithinAbs(0.65, 1e-12));
  for (int i = 0; i < 100; ++i) net.record(r.m, ab, true, 2'000'000, ch, 16);
  CHECK(r.m.link(ab).confidence <= 1.0);
  CHECK(r.m.link(ab).confidence > 0.99);
  for (int i = 0; i < 100; ++i) net.record(r.m, ab, false, 3'000'000, ch, 16);
  CHECK_THAT(r.m.link(ab).confidence, WithinAbs(NetworkOptions{}.min_confidence, 1e-12));
  CHECK(r.m.link(ab).successes == 101);
  CHECK(r.m.link(ab).failures == 100);
}

TEST_CASE("one failure keeps a link in use, a second abandons it for a three-link detour", "[unit]") {
  Ring r;
  PlaceNetwork net({}, 8, 32);
  LinkChange ch[16];
  Route route;
  const LinkId ab = r.link(r.a, r.b);
  net.record(r.m, ab, false, 1'000'000, ch, 16);  // a person in the doorway
  REQUIRE(net.plan(r.m, r.a, r.b, &route));
  CHECK(route.count == 1);
  net.record(r.m, ab, false, 2'000'000, ch, 16);  // 1 / 0.125 = 8 against the detour's 6
  REQUIRE(net.plan(r.m, r.a, r.b, &route));
  CHECK(route.count == 3);
  // Against a detour of five links (cost 10, as in the NCARAI lab) it takes three.
  PlaceNetwork net2({}, 8, 32);
  Ring r2;
  for (const LinkId l : {r2.link(r2.a, r2.d), r2.link(r2.d, r2.c), r2.link(r2.c, r2.b)})
    r2.m.link(l).confidence = 0.3;  // cost 10 in all
  int failures = 0;
  for (; failures < 10; ++failures) {
    REQUIRE(net2.plan(r2.m, r2.a, r2.b, &route));
    if (route.count == 3) break;
    net2.record(r2.m, r2.link(r2.a, r2.b), false, 1'000'000, ch, 16);
  }
  CHECK(failures == 3);
}

TEST_CASE("a failed link recovers with time towards the recovery level, never beyond", "[unit]") {
  Ring r;
  PlaceNetwork net({}, 8, 32);
  LinkChange ch[16];
  const LinkId ab = r.link(r.a, r.b);
  for (int i = 0; i < 5; ++i) net.record(r.m, ab, false, 1'000'000, ch, 16);
  const double low = r.m.link(ab).confidence;
  // Less than recovery_step in a second: nothing reported yet.
  CHECK(net.recover(r.m, 2'000'000, ch, 16) == 0);
  const NetworkOptions o;
  const double t_s = o.recovery_time_s;  // one time constant later
  REQUIRE(net.recover(r.m, 1'000'000 + static_cast<std::uint64_t>(t_s * 1e6), ch, 16) == 1);
  CHECK(ch[0].reason == ChangeReason::kRecovery);
  const double expect = o.recovery_level - (o.recovery_level - low) * std::exp(-1.0);
  CHECK_THAT(r.m.link(ab).confidence, WithinAbs(expect, 1e-9));
  net.recover(r.m, 1'000'000'000'000ull, ch, 16);
  CHECK(r.m.link(ab).confidence <= o.recovery_level + 1e-12);
  CHECK(r.m.link(ab).confidence > o.recovery_level - 0.01);
  // Links that never failed do not move.
  CHECK_THAT(r.m.link(r.link(r.b, r.c)).confidence, WithinAbs(0.5, 1e-12));
}

TEST_CASE("a success nearby moves a failed link towards recovery", "[unit]") {
  Ring r;
  PlaceNetwork net({}, 8, 32);
  LinkChange ch[16];
  const LinkId ab = r.link(r.a, r.b), bc = r.link(r.b, r.c), cd = r.link(r.c, r.d);
  net.record(r.m, ab, false, 1'000'000, ch, 16);
  net.record(r.m, cd, false, 1'000'000, ch, 16);
  const double before = r.m.link(ab).confidence;
  const int n = net.record(r.m, bc, true, 1'000'000, ch, 16);
  REQUIRE(n == 3);  // bc itself, then ab (shares b) and cd (shares c)
  CHECK(ch[1].reason == ChangeReason::kRecovery);
  CHECK(r.m.link(ab).confidence > before);
  CHECK(r.m.link(ab).confidence < NetworkOptions{}.recovery_level);
}

}  // namespace
}  // namespace magellan::controller::navigation

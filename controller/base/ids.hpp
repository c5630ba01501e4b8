// Strong index types for the taught map's rooms, places and links: a room index cannot be
// passed where a place index is meant. An id is its slot in WorldMap's fixed arrays, in
// teaching (or loading) order; -1 is "none".
#pragma once

#include <compare>

namespace magellan::controller::base {

template <typename Tag>
struct Index {
  int value = -1;

  constexpr Index() = default;
  constexpr explicit Index(int v) : value(v) {}
  constexpr bool valid() const { return value >= 0; }
  // The slot in a fixed array (callers check valid() first).
  constexpr unsigned slot() const { return static_cast<unsigned>(value); }
  friend constexpr auto operator<=>(Index, Index) = default;
};

using RoomId = Index<struct RoomTag>;
using PlaceId = Index<struct PlaceTag>;
using LinkId = Index<struct LinkTag>;

}  // namespace magellan::controller::base

// Clearance and fit checks on a world's static geometry, shared by the world-file validation
// (world_file.cpp), the tests and tools that check a world before driving in it.
#pragma once

#include <string>
#include <vector>

#include "hal/sim/world.hpp"

namespace magellan::hal::sim {

// Side of the square grid centred on each room frame: 128 cells over 50 ft (docs/recognition.md).
inline constexpr double kRoomGridSide_m = 15.24;
// Clearance a place, viewpoint, start or tour point needs from walls and furniture: the
// Nomad 200's radius (0.2286 m) rounded up.
inline constexpr double kSpotClearance_m = 0.25;
// Half the width of the straight corridor a tour leg needs (1 m wide in all).
inline constexpr double kTourHalfWidth_m = 0.5;

// The furniture as a layout arranges it; nullptr gives the default arrangement.
std::vector<Furniture> arranged_furniture(const World& world, const Layout* layout);

// Everything solid that does not move by itself: walls, furniture sides, closed doors.
std::vector<Segment> solid_segments(const World& world, const std::vector<Furniture>& furniture);

// Distance from p to the nearest segment (infinity when there are none).
double clearance(const std::vector<Segment>& solids, Vec2 p);
// Smallest distance between a segment and any of the solids.
double corridor_clearance(const std::vector<Segment>& solids, const Segment& leg);

bool segments_intersect(const Segment& a, const Segment& b);
double segment_distance(const Segment& a, const Segment& b);

bool inside_furniture(const Furniture& f, Vec2 p);
// The first furniture item containing p, or nullptr.
const Furniture* furniture_at(const std::vector<Furniture>& furniture, Vec2 p);

// Largest |x| or |y| of the room outline in the room's own frame: the outline fits the room
// grid when this is at most kRoomGridSide_m / 2.
double room_extent_in_frame(const Room& room);

// Signed area of a polygon (positive when counter-clockwise).
double polygon_area(const std::vector<Vec2>& polygon);

}  // namespace magellan::hal::sim

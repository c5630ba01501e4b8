// A simulated world: static structure, movable furniture, doors, rooms with their frames,
// places, links, mapping viewpoints, people, navigation tasks and layout variants
// (docs/worlds.md). Everything is in the world frame, metres and radians; the file
// format is documented in docs/worlds.md and parsed by world_file.cpp.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/geometry.hpp"
#include "hal/sim/fault.hpp"

namespace magellan::hal::sim {

using hal::Pose2;
using hal::Segment;
using hal::Vec2;

// Room and place names are at most this many bytes: the controller holds them inline
// (controller::base::Name), so a longer one could only be refused or cut.
inline constexpr std::size_t kMaxNameLength = 39;

// A rectangle centred on pose; length_m along the pose's x axis, width_m along its y axis.
struct Furniture {
  std::string name;
  Pose2 pose;
  double length_m = 0.0;
  double width_m = 0.0;
  std::array<Segment, 4> segments() const;
  std::array<Vec2, 4> corners() const;
};

// A doorway. When closed, the door leaf (span) is a solid segment.
struct Door {
  std::string name;
  Segment span;
  bool closed = false;
};

// A room: its outline (a polygon in the world frame) and the pose of its frame (the centre
// and axes of its room grid) in the world frame.
struct Room {
  std::string name;
  std::vector<Vec2> outline;
  Pose2 frame;
  std::string description;  // free text for people reading reports
  bool contains(Vec2 p) const;  // point in outline polygon
};

struct Place {
  std::string name;
  std::string room;  // name of the room the place belongs to
  Pose2 pose;        // world frame; the place grid is centred here
  std::string description;  // free text for people reading reports
};

// A link of the place network; bidirectional links stand for both directed pairs.
struct Link {
  std::string from;
  std::string to;
  double confidence = 0.5;  // initial confidence, in (0, 1]
  bool bidirectional = true;
};

struct Viewpoint {
  std::string room;
  Pose2 pose;
};

// A person walking a polyline path at a speed. With loop the path closes on itself;
// otherwise the person walks to the end and back.
struct Person {
  std::string name;
  std::vector<Vec2> path;
  double speed_mps = 1.0;
  double radius_m = 0.25;
  double pause_s = 0.0;  // pause at each path vertex
  bool loop = false;
  // A person the robot keeps waiting this long turns round and walks the path back.
  double patience_s = 4.0;
};

struct Task {
  std::string from;  // place names
  std::string to;
};

struct FurnitureMove {
  std::string furniture;        // name of an existing furniture item
  std::optional<Pose2> pose;    // new pose, or nothing when removed
  bool removed = false;
};

// A named furniture arrangement applied after teaching ("rearranged").
struct Layout {
  std::string name;
  std::vector<FurnitureMove> moves;
  std::vector<Furniture> added;  // new furniture that appears in this layout
};

struct World {
  std::string name;
  std::string description;
  std::string source;            // file the world came from (for messages)
  std::vector<Segment> walls;    // static structure, from [[wall]] polylines and any floor plan
  std::vector<Furniture> furniture;
  std::vector<Door> doors;
  std::vector<Room> rooms;
  std::vector<Place> places;
  std::vector<Link> links;
  std::vector<Viewpoint> viewpoints;
  std::vector<Person> people;
  std::vector<Task> tasks;
  std::vector<Layout> layouts;
  std::vector<Vec2> tour;        // waypoints of the scripted route `magellan sim` drives
  // Faults the hosts arm once the map is ready ([[fault]], docs/faults.md).
  std::vector<Fault> faults;
  Pose2 start;                   // the robot's initial true pose

  const Room* find_room(std::string_view name) const;
  const Place* find_place(std::string_view name) const;
  const Layout* find_layout(std::string_view name) const;
  int room_index(std::string_view name) const;   // -1 when unknown
  int place_index(std::string_view name) const;  // -1 when unknown
  // The room containing a world point (first match), or nullptr.
  const Room* room_at(Vec2 p) const;
  // A place's pose expressed in its room's frame.
  Pose2 place_in_room_frame(const Place& p) const;
};

// Parses a world file. base_dir resolves relative paths (the floor plan). Throws
// hal::io::ConfigError naming file, line and key on any fault.
World parse_world(std::string_view toml_text, const std::string& source_name,
                  const std::string& base_dir);
// Loads a world from a path, or a built-in world by name ("ncarai", "stanford").
World load_world(const std::string& path_or_name);
// True when load_world takes path_or_name for a built-in name (no '/', no ".toml" ending),
// not a file.
bool names_builtin_world(const std::string& path_or_name);
// Names of the built-in worlds.
std::vector<std::string> builtin_world_names();

}  // namespace magellan::hal::sim

// ObstacleMemory's state hash: equal memories hash equal, and a point's position, time and
// source each change it (replay compares the hash every tick).
#include <catch2/catch.hpp>

#include "controller/navigation/obstacle_memory.hpp"
#include "hal/io/robot_config_file.hpp"

using namespace magellan;
using controller::navigation::ObstacleMemory;
using controller::navigation::ObstaclePoint;
using controller::navigation::PointSource;

namespace {

std::uint64_t hash_with(const ObstaclePoint& last) {
  ObstacleMemory m({}, hal::io::default_robot_config());
  m.add_point({{1.0, 0.5}, 100, PointSource::kSonar});
  m.add_point({{-0.25, 2.0}, 200, PointSource::kLaser});
  m.add_point(last);
  return m.state_hash();
}

}  // namespace

TEST_CASE("the obstacle memory's state hash sees every point's position, time and source", "[unit]") {
  const ObstaclePoint p{{0.75, -1.5}, 300, PointSource::kIr};
  const std::uint64_t base = hash_with(p);
  CHECK(hash_with(p) == base);
  CHECK(hash_with({{0.75000001, -1.5}, 300, PointSource::kIr}) != base);
  CHECK(hash_with({{0.75, -1.49}, 300, PointSource::kIr}) != base);
  CHECK(hash_with({{0.75, -1.5}, 301, PointSource::kIr}) != base);
  CHECK(hash_with({{0.75, -1.5}, 300, PointSource::kLaser}) != base);
}

TEST_CASE("the obstacle memory tells the room map's points from the others", "[unit]") {
  // A room grid all free but for an occupied wall cell at (1.0, 0.0): a point there (or a cell
  // off, the pose being good to a cell) is the map's; a point in the free middle is not; with
  // no grid every point counts as mapped.
  controller::grid::EvidenceGrid room;
  for (int y = 0; y < room.height(); ++y)
    for (int x = 0; x < room.width(); ++x) room.set_log_odds(x, y, -50);
  const auto wall = room.world_to_cell({1.0, 0.0});
  REQUIRE(wall);
  room.set_log_odds(wall->x, wall->y, 100);
  const hal::Vec2 points[] = {{1.0, 0.0}, {1.0 + room.resolution(), 0.0}, {-0.5, 0.6}};
  CHECK(controller::navigation::on_room_map(&room, points[0]));
  CHECK(controller::navigation::on_room_map(&room, points[1]));
  CHECK_FALSE(controller::navigation::on_room_map(&room, points[2]));
  for (const hal::Vec2& q : points) CHECK(controller::navigation::on_room_map(nullptr, q));
}

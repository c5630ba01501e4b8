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

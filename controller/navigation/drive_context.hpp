// What every reactive behaviour sees in a period: the robot's pose and motion, the obstacle
// memory, the room grid (when there is one), the link it follows, and the bumpers; and how
// each candidate command moves the robot.
#pragma once

#include <array>
#include <cstdint>

#include "controller/grid/evidence_grid.hpp"
#include "controller/navigation/candidate_set.hpp"
#include "controller/navigation/obstacle_memory.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::navigation {

struct DriveContext {
  hal::Pose2 pose;                          // odometry pose, active room frame
  double speed_mps = 0.0;                   // translation commanded last period
  std::uint64_t now_us = 0;
  std::uint32_t bumpers = 0;
  int bumper_segments = 0;
  double radius_m = 0.2286;                 // the robot's body
  const ObstacleMemory* obstacles = nullptr;
  const grid::EvidenceGrid* room_grid = nullptr;  // null: no map to compare with
  hal::Vec2 from;                           // the link followed: from its start ...
  hal::Vec2 goal;                           // ... to the next place's centre
};

// One vote per candidate in [-1, 1]; vetoed candidates may not be chosen.
using Votes = std::array<double, kMaxCandidates>;
using Vetoes = std::array<bool, kMaxCandidates>;

// The pose after travelling s metres (backing: s along the negative direction) with a
// candidate; a spin turns by spin_radps over s / max_speed seconds, staying put.
hal::Pose2 along(const hal::Pose2& p, const DriveCandidate& c, double s, double max_speed_mps);

}  // namespace magellan::controller::navigation

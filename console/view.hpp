// What a window reads in a frame: the controller through its read-only side (snapshot, map,
// the recognizer's ranking, the localizer's grids), the simulated truth when there is a
// world, and what the console keeps of the past. Windows act only through Operator.
#pragma once

#include <cstdint>
#include <string>

#include "console/command_book.hpp"
#include "console/journal.hpp"
#include "console/link_history.hpp"
#include "console/rate.hpp"
#include "controller/core/controller.hpp"
#include "hal/sim/simulator.hpp"

namespace magellan::console {

struct Status {
  std::string world;     // the world's name; empty when inspecting a database
  std::string db_path;
  Rate rate = Rate::kPaused;
  std::uint64_t ticks = 0;        // ticks this session ran, across reloads of the controller
  double ticks_per_second = 0.0;  // measured over the last second of wall time
  double frame_ms = 0.0;          // the last frame, ticks and drawing
  double tick_ms_max = 0.0;       // the slowest tick of the last second
  // Counts controller rebuilds (reloads after a deletion): views that cache something of the
  // map (grid textures) start over when it changes.
  std::uint64_t generation = 0;
};

struct View {
  const controller::core::Controller& controller;
  const hal::sim::Simulator* sim;  // null: a database opened for inspection, no robot
  const Journal& journal;
  const CommandBook& commands;
  const LinkHistory& history;
  const Status& status;

  const controller::core::Snapshot& snapshot() const { return controller.snapshot(); }
  const controller::map::WorldMap& map() const { return controller.map(); }
  bool inspecting() const { return sim == nullptr; }
};

}  // namespace magellan::console

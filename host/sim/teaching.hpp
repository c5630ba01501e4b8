// Teaching a simulated world the way the paper's operators did (paper 3.1): put the robot at
// each mapping viewpoint and each place by hand, tell it the pose in the room's frame, and let
// it sweep. Then hand it the room-to-room transforms and the links of the world file, as
// commands like everything else the map learns.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "controller/core/controller.hpp"
#include "hal/sim/simulator.hpp"
#include "host/map_database.hpp"
#include "host/run_loop.hpp"

namespace magellan::host::sim {

struct TeachReport {
  int rooms = 0;
  int viewpoints = 0;
  int places = 0;
  int links = 0;                    // directed links submitted
  int transforms = 0;               // room transforms submitted
  double sweep_seconds_mean = 0.0;  // simulated time per sweep
  int sonar_readings = 0;           // sonar readings the sweeps took
  int sonar_dropped = 0;            // ... of which beyond the laser's nearest surface (dropped)
  double simulated_seconds = 0.0;   // all teaching
  bool loaded = false;              // the map came from a database, not from teaching
  std::int64_t map_generation = 0;  // ... and its generation there (host::save_room_grids)
};

// Controller options sized for a world: capacities from its rooms, places and links, with room
// to teach a few more (an operator at the console), everything else at its defaults.
controller::core::ControllerOptions options_for(const hal::sim::World& world,
                                                controller::core::ControllerOptions options = {});

// What a stored map must hold to be this world's.
MapExpectation expectation_of(const hal::sim::World& world);

// Picks the robot up and sets it down at a world pose, as an operator would: the turret keeps
// its angle relative to the base (the encoders keep counting from where they were).
void put_down(hal::sim::Simulator& sim, const hal::Pose2& world_pose);

// A world pose expressed in its room's frame.
hal::Pose2 to_room_frame(const hal::sim::World& world, const std::string& room, const hal::Pose2& world_pose);

// Teaches every room viewpoint and every place, then submits the room transforms and links
// (SetRoomTransform, AddLink): they take effect at the start of the next tick. Every event the
// controller emits meanwhile goes to on_event (after its tick), so a host can persist what was
// taught as it happens. Throws std::runtime_error when the controller refuses or a sweep fails.
TeachReport teach_world(hal::sim::Simulator& sim, RunLoop& loop,
                        const std::function<void(int done, int total)>& progress,
                        const RunLoop::EventSink& on_event = nullptr);

// Runs the ticks that apply the transforms and links teach_world submitted (until their events
// are back), then those that compare the place grids with each other (look-alike places);
// throws when a command is refused.
void apply_network(RunLoop& loop, const TeachReport& taught, const RunLoop::EventSink& on_event);

// The map a run works on: loaded from db_path when that file holds one (the report then gives
// its rooms and places, and loaded), else taught in memory with progress on the terminal, its
// network applied and its places compared.
TeachReport load_or_teach(const std::string& db_path, hal::sim::Simulator& sim, RunLoop& loop);

}  // namespace magellan::host::sim

// Teaching a simulated world the way the paper's operators did (paper 3.1): put the robot at
// each mapping viewpoint and each place by hand, tell it the pose in the room's frame, and let
// it sweep. Then hand it the room-to-room transforms and the links of the world file.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "controller/app/host.hpp"
#include "controller/core/controller.hpp"
#include "hal/sim/simulator.hpp"

namespace magellan::app {

struct TeachReport {
  int rooms = 0;
  int viewpoints = 0;
  int places = 0;
  int links = 0;
  int transforms = 0;
  double sweep_seconds_mean = 0.0;  // simulated time per sweep
  int sonar_readings = 0;           // sonar readings the sweeps took
  int sonar_dropped = 0;            // ... of which beyond the laser's nearest surface (dropped)
  double simulated_seconds = 0.0;   // all teaching
  bool loaded = false;              // the map came from a database, not from teaching
};

// Runs the host until pred() holds or max_ticks pass; returns whether pred() held. Events go
// to sink as they come.
bool run_until(Host& host, const std::function<bool()>& pred, int max_ticks,
               const Host::EventSink& sink);

// Picks the robot up and sets it down at a world pose, as an operator would: the turret keeps
// its angle relative to the base (the encoders keep counting from where they were).
void put_down(sim::Simulator& sim, const hal::Pose2& world_pose);

// A world pose expressed in its room's frame.
hal::Pose2 to_room_frame(const sim::World& world, const std::string& room, const hal::Pose2& world_pose);

// Teaches every room viewpoint, every place, the room transforms and the links. Every event
// the controller emits meanwhile goes to on_event (after its tick), so a host can persist what
// was taught as it happens. Throws std::runtime_error when the controller refuses or a sweep
// fails.
TeachReport teach_world(sim::Simulator& sim, controller::core::Controller& ctl, Host& host,
                        const std::function<void(int done, int total)>& progress,
                        const Host::EventSink& on_event = nullptr);

}  // namespace magellan::app

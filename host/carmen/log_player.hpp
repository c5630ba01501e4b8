// Plays stretches of a CARMEN log through a controller: each play starts a fresh backend at a
// scan (the host seeks in the log the way an operator carries a robot to a spot), with the
// robot clock going on from the play before. Also what every CARMEN run shares: the
// controller's options for a log, and teaching the room grid from stretches of it.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"
#include "hal/carmen/carmen_backend.hpp"
#include "host/carmen/track.hpp"
#include "host/run_loop.hpp"

namespace magellan::host::carmen {

inline constexpr const char* kRoomName = "building";

class LogPlayer {
 public:
  LogPlayer(const hal::carmen::CarmenLog& log, const hal::RobotConfig& robot,
            controller::core::Controller& ctl);

  // A fresh backend at scan `first`: its frame is the next the controller reads.
  void start(std::size_t first, const hal::carmen::CarmenBackendOptions& options);
  // Queues a command; throws when the inbox is full.
  void submit(const controller::core::Command& c);
  // One period.
  void step(const RunLoop::EventSink& sink) { loop_->step(sink); }
  // Runs until the controller emits an event for which done(e) holds (returned), for at most
  // max_periods; throws when it does not come, or when the controller rejects a command.
  // Every event also goes to `also`; after each period, `ticked(job_ran)` says whether the
  // period began with a recognition job running.
  controller::core::Event run_until(const std::function<bool(const controller::core::Event&)>& done,
                                    std::uint64_t max_periods, const RunLoop::EventSink& also = nullptr,
                                    const std::function<void(bool job_ran)>& ticked = nullptr);

  hal::carmen::CarmenBackend& backend() { return *backend_; }
  RunLoop& loop() { return *loop_; }
  controller::core::Controller& controller() { return ctl_; }

 private:
  const hal::carmen::CarmenLog& log_;
  hal::RobotConfig robot_;
  controller::core::Controller& ctl_;
  std::unique_ptr<hal::carmen::CarmenBackend> backend_;
  std::unique_ptr<RunLoop> loop_;
};

// Controller options for a log's track: room grids of the track's size at its resolution,
// one room, `places` places and `stretch_capacity` held scans, everything else at its default.
controller::core::ControllerOptions options_for(const Track& track, int places, int stretch_capacity);

// Teaches room kRoomName from the given runs of scans (each: the operator's pose at its first
// scan, then a room stretch over it), the odometry exact (the corrected poses). Returns the
// scans fused.
int teach_room(LogPlayer& player, const Track& track, const std::vector<Track::Run>& runs);

}  // namespace magellan::host::carmen

#include "host/carmen/log_player.hpp"

#include <stdexcept>

namespace magellan::host::carmen {

namespace command = controller::core::command;
using controller::core::CommandRejected;
using controller::core::Event;
using controller::core::EventType;

LogPlayer::LogPlayer(const hal::carmen::CarmenLog& log, const hal::RobotConfig& robot,
                     controller::core::Controller& ctl)
    : log_(log), robot_(robot), ctl_(ctl) {}

void LogPlayer::start(std::size_t first, const hal::carmen::CarmenBackendOptions& options) {
  const std::uint64_t now = backend_ ? backend_->now_us() + robot_.period_us : 0;
  loop_.reset();
  backend_ = std::make_unique<hal::carmen::CarmenBackend>(log_, robot_, options, first, now);
  loop_ = std::make_unique<RunLoop>(*backend_, ctl_);
}

void LogPlayer::submit(const controller::core::Command& c) {
  if (!ctl_.submit(c)) throw std::runtime_error("the controller's inbox is full");
}

Event LogPlayer::run_until(const std::function<bool(const Event&)>& done, std::uint64_t max_periods,
                           const RunLoop::EventSink& also, const std::function<void(bool)>& ticked) {
  Event found;
  bool got = false;
  for (std::uint64_t t = 0; t < max_periods && !got; ++t) {
    const bool job = ctl_.snapshot().activity == controller::core::Activity::kRecognizing;
    loop_->step([&](const Event& e) {
      if (also) also(e);
      if (const auto* r = e.get<CommandRejected>())
        throw std::runtime_error(log_.source + ": the controller refused a " +
                                 controller::core::to_string(r->command) + " command: " +
                                 controller::core::to_string(r->reason));
      if (!got && done(e)) found = e, got = true;
    });
    if (ticked) ticked(job);
  }
  if (!got) throw std::runtime_error(log_.source + ": the controller did not answer within " +
                                     std::to_string(max_periods) + " periods");
  return found;
}

controller::core::ControllerOptions options_for(const Track& track, int places, int stretch_capacity) {
  controller::core::ControllerOptions o;
  o.grid.resolution_m = track.room.resolution_m;
  o.room_width = track.room.width;
  o.room_height = track.room.height;
  o.max_rooms = 3;  // the building, and room to teach two more
  o.max_places = places + 8;
  o.stretch_capacity = stretch_capacity;
  return o;
}

int teach_room(LogPlayer& player, const Track& track, const std::vector<Track::Run>& runs) {
  int fused = 0;
  for (const Track::Run& r : runs) {
    player.start(static_cast<std::size_t>(r.first), {});
    player.submit(command::set_pose(track.poses[static_cast<std::size_t>(r.first)], kRoomName));
    const int scans = r.last - r.first + 1;
    player.submit(command::add_room_stretch(kRoomName, scans));
    player.run_until([](const Event& e) { return e.type() == EventType::kViewpointAdded; },
                     static_cast<std::uint64_t>(player.backend().schedule()[static_cast<std::size_t>(r.last)] -
                                                player.backend().schedule()[static_cast<std::size_t>(r.first)]) + 10);
    fused += scans;
  }
  return fused;
}

}  // namespace magellan::host::carmen

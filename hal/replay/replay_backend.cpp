#include "hal/replay/replay_backend.hpp"

namespace magellan::hal::replay {

ReplayBackend::ReplayBackend(LogReader reader, const RobotConfig& robot)
    : reader_(std::move(reader)), robot_(robot) {
  at_end_ = !reader_.next(record_);
}

void ReplayBackend::advance() {
  if (at_end_) return;
  at_end_ = !reader_.next(record_);
}

}  // namespace magellan::hal::replay

#include "host/carmen/log_map.hpp"

#include "host/carmen/log_player.hpp"
#include "storage/controller_map.hpp"

namespace magellan::host::carmen {

LogMap build_map(const hal::carmen::CarmenLog& log, double resolution_m, const TrackOptions& o) {
  const Track track = make_track(log, resolution_m, o);
  const hal::RobotConfig robot = hal::carmen::robot_config(log);
  controller::core::Controller ctl(robot, options_for(track, 0, 0));
  LogPlayer player(log, robot, ctl);
  LogMap m;
  m.scans = teach_room(player, track, {{0, track.scans() - 1}});
  const controller::grid::EvidenceGrid& g = ctl.map().room(ctl.map().find_room(kRoomName)).grid;
  m.grid = storage::to_record(g, "room", track.room.in_log);
  m.occupied = g.count(controller::grid::CellState::kOccupied);
  m.free = g.count(controller::grid::CellState::kFree);
  m.unknown = g.count(controller::grid::CellState::kUnknown);
  return m;
}

}  // namespace magellan::host::carmen

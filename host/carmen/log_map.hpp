// One evidence grid from a whole CARMEN log (magellan carmen map): every scan fused into the
// room grid at its corrected pose, through the controller (a room stretch over the log), as a
// grid record placed in the log's frame, for export as a map_server map.
#pragma once

#include "hal/carmen/carmen_log.hpp"
#include "host/carmen/track.hpp"
#include "storage/records.hpp"

namespace magellan::host::carmen {

struct LogMap {
  storage::GridRecord grid;  // origin: the grid centre in the log frame
  int scans = 0;             // fused
  long occupied = 0, free = 0, unknown = 0;
};

LogMap build_map(const hal::carmen::CarmenLog& log, double resolution_m, const TrackOptions& options = {});

}  // namespace magellan::host::carmen

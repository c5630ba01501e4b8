#include "app/record_option.hpp"

#include "host/replay/recorder.hpp"
#include "host/sim/world_hash.hpp"

namespace magellan::app {

void add_record_option(CLI::App& cmd, std::string& path) {
  cmd.add_option("--record", path,
                 "Record every tick of the run (sensor frames, operator commands, command frames, "
                 "state hashes) into this replay log; `magellan replay PATH` replays it (docs/replay.md)");
}

host::ObserverFactory recorder(const std::string& path, const std::string& command, const std::string& world,
                               std::uint64_t seed, const std::string& db) {
  if (path.empty()) return nullptr;
  host::replay::RecordInfo info{command, world, host::sim::world_hash(world), seed, db};
  return [path, info](const controller::core::Controller& ctl) -> std::unique_ptr<host::TickObserver> {
    return std::make_unique<host::replay::Recorder>(path, info, ctl);
  };
}

}  // namespace magellan::app

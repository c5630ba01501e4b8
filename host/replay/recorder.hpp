// Records a run into a replay log (docs/replay.md) as a run-loop observer: before each tick it
// copies the sensor frame and the commands waiting in the controller's inbox, after it the
// command frame and the state hash, and writes the record at once -- outside the tick, into
// buffers reserved when the recorder is made. Attaching it is one line:
//
//   host::replay::Recorder recorder(path, info, controller);
//   loop.observe(&recorder);
//
// The header goes out before the first tick (the map is loaded by then); every record is
// flushed to the operating system as it is complete, so a recorder killed at any moment leaves
// a log that replays up to its last whole record. close() (or the destructor, quietly) adds
// the end record.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"
#include "hal/replay/log_writer.hpp"
#include "host/tick_observer.hpp"

namespace magellan::host::replay {

// What the header says about the run (the rest comes from the controller).
struct RecordInfo {
  std::string command;       // the subcommand recorded: "localize"
  std::string world;         // as given: "ncarai" or a path
  std::uint64_t world_hash = 0;
  std::uint64_t seed = 0;
  std::string map_database;  // where a loaded map came from (ignored when none was loaded)
};

class Recorder : public TickObserver {
 public:
  // Creates the log (throws std::runtime_error naming it) and reserves its buffers for the
  // controller's inbox capacity.
  Recorder(const std::string& path, RecordInfo info, const controller::core::Controller& controller);
  ~Recorder() override;

  void before_tick(const hal::SensorFrame& frame, const controller::core::Controller& controller) override;
  void after_tick(const hal::CommandFrame& command, const controller::core::Controller& controller) override;
  // The header (when no tick ran) and the end record; throws when they cannot be written.
  void close();
  void finish() override { close(); }
  std::uint64_t ticks() const { return ticks_; }

 private:
  void write_header();

  hal::replay::LogWriter writer_;
  RecordInfo info_;
  const controller::core::Controller& controller_;
  std::vector<std::uint8_t> record_;    // the record being built
  std::vector<std::uint8_t> commands_;  // the commands taken this tick, encoded
  std::uint16_t command_count_ = 0;
  hal::SensorFrame frame_;
  std::uint64_t ticks_ = 0;
  bool header_written_ = false;
  bool closed_ = false;
};

}  // namespace magellan::host::replay

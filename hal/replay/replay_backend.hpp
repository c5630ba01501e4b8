// A replay log played as a robot (hal::RobotBackend): the recorded sensor frames one period
// after another, whatever is commanded. Beside each frame it offers what the log says the
// controller did with it -- the operator commands taken that tick (as their encoded bytes),
// the command frame and the state hash -- so a host can feed the commands and compare.
#pragma once

#include <string>

#include "hal/replay/log_reader.hpp"
#include "hal/robot_backend.hpp"

namespace magellan::hal::replay {

class ReplayBackend : public RobotBackend {
 public:
  // Reads the first tick record (a log of none has at_end() at once).
  ReplayBackend(LogReader reader, const RobotConfig& robot);

  const RobotConfig& config() const override { return robot_; }
  const SensorFrame& read() const override { return record_.frame; }
  void write(const CommandFrame& command) override { written_ = command; }
  void advance() override;
  std::uint64_t now_us() const override { return record_.frame.timestamp_us; }

  // No record left: the log's tail (LogReader::tail) says how it ended.
  bool at_end() const { return at_end_; }
  // The record of the current period (valid unless at_end()).
  const TickRecord& record() const { return record_; }
  // The command frame written in the current period.
  const CommandFrame& written() const { return written_; }
  const LogReader& reader() const { return reader_; }

 private:
  LogReader reader_;
  RobotConfig robot_;
  TickRecord record_;
  CommandFrame written_;
  bool at_end_ = false;
};

}  // namespace magellan::hal::replay

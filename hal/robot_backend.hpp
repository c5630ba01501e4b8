// The interface every backend (simulator, log replay, a real Nomad 200) implements. The HAL
// owns the clock: the host reads a frame, gives the controller's command, then advances.
#pragma once

#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::hal {

class RobotBackend {
 public:
  virtual ~RobotBackend() = default;
  RobotBackend() = default;
  RobotBackend(const RobotBackend&) = delete;
  RobotBackend& operator=(const RobotBackend&) = delete;

  virtual const RobotConfig& config() const = 0;
  // The sensor frame for the current period.
  virtual const SensorFrame& read() const = 0;
  // The command for the current period (velocities and encoder redefinitions).
  virtual void write(const CommandFrame& command) = 0;
  // Runs one period (on hardware: waits for it) and takes the next readings.
  virtual void advance() = 0;
  // Robot clock, microseconds since the backend started.
  virtual std::uint64_t now_us() const = 0;
};

}  // namespace magellan::hal

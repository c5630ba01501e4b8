// What a run loop shows an observer each period, around the tick and never inside it: the
// frame the controller is given (its inbox then holds the commands it will take) and the
// command frame it answered. A replay recorder (host/replay/recorder.hpp) is one.
#pragma once

#include <functional>
#include <memory>

#include "controller/core/controller.hpp"
#include "hal/frames.hpp"

namespace magellan::host {

class TickObserver {
 public:
  virtual ~TickObserver() = default;
  TickObserver() = default;
  TickObserver(const TickObserver&) = delete;
  TickObserver& operator=(const TickObserver&) = delete;

  // Before tick(frame).
  virtual void before_tick(const hal::SensorFrame& frame, const controller::core::Controller& controller) = 0;
  // After tick() returned `command`.
  virtual void after_tick(const hal::CommandFrame& command, const controller::core::Controller& controller) = 0;
  // The run is over: write what is left (a recorder's end record); throws when it cannot.
  virtual void finish() {}
};

// How a run that builds its own controller and loop takes an observer (a `--record PATH`):
// called once with the controller, before the first tick; nullptr or an empty function: none.
using ObserverFactory = std::function<std::unique_ptr<TickObserver>(const controller::core::Controller&)>;

}  // namespace magellan::host

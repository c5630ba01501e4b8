// The host loop every program shares: one period = read the backend's frame, tick the
// controller, write its command, advance the backend, hand the controller's events on.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

#include "controller/core/controller.hpp"
#include "hal/robot_backend.hpp"
#include "host/tick_observer.hpp"

namespace magellan::host {

class RunLoop {
 public:
  using EventSink = std::function<void(const controller::core::Event&)>;
  RunLoop(hal::RobotBackend& backend, controller::core::Controller& controller)
      : backend_(backend), controller_(controller) {}

  // Runs one period and hands every event the controller emitted to sink.
  void step(const EventSink& sink) {
    const hal::SensorFrame& frame = backend_.read();
    if (observer_) observer_->before_tick(frame, controller_);
    const auto t0 = std::chrono::steady_clock::now();
    const hal::CommandFrame cmd = controller_.tick(frame);
    last_tick_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (observer_) observer_->after_tick(cmd, controller_);
    backend_.write(cmd);
    backend_.advance();
    controller::core::Event e;
    while (controller_.poll(e))
      if (sink) sink(e);
  }

  // Steps until pred() holds or max_ticks pass; returns whether pred() held. pred is asked
  // before every period.
  bool run_until(const std::function<bool()>& pred, std::uint64_t max_ticks, const EventSink& sink) {
    for (std::uint64_t t = 0; t < max_ticks; ++t) {
      if (pred()) return true;
      step(sink);
    }
    return pred();
  }

  // Every period from now on is shown to `observer` (a replay recorder), borrowed; nullptr
  // stops. Its time is not part of last_tick_seconds().
  void observe(TickObserver* observer) { observer_ = observer; }

  // Wall time the last tick() took (the host measures; the controller has no clock).
  double last_tick_seconds() const { return last_tick_s_; }
  controller::core::Controller& controller() { return controller_; }
  hal::RobotBackend& backend() { return backend_; }

 private:
  double last_tick_s_ = 0.0;
  TickObserver* observer_ = nullptr;
  hal::RobotBackend& backend_;
  controller::core::Controller& controller_;
};

}  // namespace magellan::host

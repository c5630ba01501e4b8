// The host loop shared by the subcommands: one period = read the backend's frame, tick the
// controller, write its command, advance the backend, drain the controller's events.
#pragma once

#include <chrono>
#include <functional>

#include "controller/core/controller.hpp"
#include "hal/robot_backend.hpp"

namespace magellan::app {

class Host {
 public:
  using EventSink = std::function<void(const controller::core::Event&)>;
  Host(hal::RobotBackend& backend, controller::core::Controller& controller)
      : backend_(backend), controller_(controller) {}

  // Runs one period and hands every event the controller emitted to sink.
  void step(const EventSink& sink) {
    const auto t0 = std::chrono::steady_clock::now();
    const hal::CommandFrame cmd = controller_.tick(backend_.read());
    last_tick_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    backend_.write(cmd);
    backend_.advance();
    controller::core::Event e;
    while (controller_.poll(e))
      if (sink) sink(e);
  }

  // Wall time the last tick() took (the host measures; the controller has no clock).
  double last_tick_seconds() const { return last_tick_s_; }

 private:
  double last_tick_s_ = 0.0;
  hal::RobotBackend& backend_;
  controller::core::Controller& controller_;
};

}  // namespace magellan::app

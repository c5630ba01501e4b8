// The host loop shared by the subcommands: one period = read the backend's frame, tick the
// controller, write its command, advance the backend, drain the controller's events.
#pragma once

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
    const hal::CommandFrame cmd = controller_.tick(backend_.read());
    backend_.write(cmd);
    backend_.advance();
    controller::core::Event e;
    while (controller_.poll(e))
      if (sink) sink(e);
  }

 private:
  hal::RobotBackend& backend_;
  controller::core::Controller& controller_;
};

}  // namespace magellan::app

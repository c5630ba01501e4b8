// A controller driven by the simulator through the host's run loop, with every event
// recorded: what most controller and host tests need, built in one line.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "controller/core/controller.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/sim/simulator.hpp"
#include "host/run_loop.hpp"
#include "host/sim/teaching.hpp"
#include "tests/support/event_recorder.hpp"

namespace magellan::test {

class Rig {
 public:
  // A world by name (built-in or file), the simulator seeded, a controller with options.
  Rig(const std::string& world, std::uint64_t seed,
      const controller::core::ControllerOptions& options = controller::core::ControllerOptions{})
      : Rig(hal::sim::load_world(world), seed, options) {}
  Rig(const hal::sim::World& world, std::uint64_t seed,
      const controller::core::ControllerOptions& options = controller::core::ControllerOptions{})
      : sim(world, hal::io::default_robot_config(), hal::sim::default_sim_config(), seed),
        ctl(sim.config(), options),
        loop(sim, ctl) {}
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  // Queues a command; throws when the inbox is full.
  void submit(const controller::core::Command& c) {
    if (!ctl.submit(c)) throw std::runtime_error("the controller's inbox is full");
  }
  // Runs n periods, recording events (and handing each to on_event, when given).
  void step(int n = 1, const host::RunLoop::EventSink& on_event = nullptr) {
    for (int i = 0; i < n; ++i) loop.step(sink(on_event));
  }
  // Runs until pred() holds (asked before each period) or max_ticks pass.
  bool run_until(const std::function<bool()>& pred, std::uint64_t max_ticks,
                 const host::RunLoop::EventSink& on_event = nullptr) {
    return loop.run_until(pred, max_ticks, sink(on_event));
  }
  // Runs until an event of the kind arrives; returns it (nullptr after max_ticks).
  const controller::core::Event* run_until_event(controller::core::EventType t, std::uint64_t max_ticks) {
    const int before = events.count(t);
    run_until([&] { return events.count(t) > before; }, max_ticks);
    return events.count(t) > before ? events.last(t) : nullptr;
  }
  // Teaches the whole world (every viewpoint and place, then the transforms and links) as
  // `magellan teach` does; events go to on_event as well as to the recorder.
  host::sim::TeachReport teach(const host::RunLoop::EventSink& on_event = nullptr) {
    const host::sim::TeachReport r = host::sim::teach_world(sim, loop, nullptr, sink(on_event));
    host::sim::apply_network(loop, r, sink(on_event));
    return r;
  }
  // Puts the robot down at a world pose and recognizes there (over 360 deg, or with the
  // heading prior); returns the Recognized event (throws when none comes).
  controller::core::Recognized recognize_at(const hal::Pose2& world_pose,
                                            std::optional<double> heading_prior = std::nullopt) {
    host::sim::put_down(sim, world_pose);
    submit(heading_prior ? controller::core::command::recognize_with_heading(*heading_prior, false, 99)
                         : controller::core::command::recognize(false, 99));
    const controller::core::Event* e = run_until_event(controller::core::EventType::kRecognized, 20000);
    if (!e) throw std::runtime_error("recognition did not finish");
    return *e->get<controller::core::Recognized>();
  }
  // The simulated truth in a room's frame of the world.
  hal::Pose2 truth_in(const std::string& room) const {
    return host::sim::to_room_frame(sim.world(), room, sim.truth().pose);
  }
  hal::Pose2 in_room(const std::string& room, const hal::Pose2& world_pose) const {
    return host::sim::to_room_frame(sim.world(), room, world_pose);
  }

  hal::sim::Simulator sim;
  controller::core::Controller ctl;
  host::RunLoop loop;
  EventRecorder events;

 private:
  host::RunLoop::EventSink sink(const host::RunLoop::EventSink& also) {
    return [this, also](const controller::core::Event& e) {
      events.record(e);
      if (also) also(e);
    };
  }
};

}  // namespace magellan::test

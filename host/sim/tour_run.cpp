#include "host/sim/tour_run.hpp"

#include <cmath>
#include <stdexcept>

#include "controller/core/controller.hpp"
#include "host/run_loop.hpp"
#include "host/sim/teaching.hpp"

namespace magellan::host::sim {

namespace command = controller::core::command;
using controller::core::Event;
using controller::core::EventType;

TourRun run_tour(const hal::sim::World& world, const hal::RobotConfig& robot, double seconds,
                 std::uint64_t seed, bool people,
                 const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  if (world.tour.empty()) throw std::runtime_error(world.source + ": the world has no tour to drive");
  hal::sim::Simulator simulator(world, robot, hal::sim::default_sim_config(), seed);
  simulator.set_people_enabled(people);
  controller::core::Controller ctl(robot, options_for(world));
  RunLoop loop(simulator, ctl);

  // The operator tells the robot where it starts; from then on it has odometry only.
  ctl.submit(command::set_pose(world.start));
  std::size_t next = 0;
  std::uint32_t id = 0;
  auto send_next = [&] {
    ctl.submit(command::go_to({world.tour[next].x, world.tour[next].y, 0.0}, false, ++id));
    next = (next + 1) % world.tour.size();
  };
  send_next();

  TourRun r;
  const auto ticks = static_cast<std::uint64_t>(std::llround(seconds / robot.period_s()));
  for (std::uint64_t t = 0; t < ticks; ++t) {
    loop.step([&](const Event& e) {
      if (e.type() == EventType::kGoalReached) ++r.goals_reached;
      if (e.type() == EventType::kGoalFailed) ++r.goals_failed;
      if (e.type() == EventType::kBumped) ++r.bumps;
      if (e.type() == EventType::kGoalReached || e.type() == EventType::kGoalFailed) send_next();
    });
    if (progress) progress(t + 1, ticks);
  }
  r.stats = simulator.stats();
  r.simulated_s = static_cast<double>(ticks) * robot.period_s();
  const hal::Pose2 odo = simulator.encoder_pose();
  const hal::Pose2 truth = simulator.truth().pose;
  r.odometry_error_m = std::hypot(odo.x - truth.x, odo.y - truth.y);
  r.odometry_heading_error_deg = std::abs(hal::rad_to_deg(hal::wrap_angle(odo.theta - truth.theta)));
  return r;
}

}  // namespace magellan::host::sim

#include "host/sim/localization_run.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "hal/io/robot_config_file.hpp"
#include "hal/sim/simulator.hpp"
#include "host/map_database.hpp"
#include "host/report.hpp"
#include "host/sim/route.hpp"
#include "host/sim/teaching.hpp"

namespace magellan::host::sim {

namespace command = controller::core::command;
using controller::core::Event;
using controller::core::EventType;
using controller::core::PoseCorrected;
using controller::core::RegistrationRejected;

namespace {

// Drives the legs of a Route: sends each leg as a GoToPose in the active room's frame,
// announces a room change when a leg crosses a doorway, retries a failed leg and gives it up
// after five tries.
class LegDriver {
 public:
  LegDriver(const hal::sim::World& world, const hal::sim::Layout* layout, std::uint64_t seed,
            const hal::sim::Room& start_room, controller::core::Controller& ctl)
      : world_(world), route_(world, layout, seed ^ 0x10CA112Eull), ctl_(ctl), active_(&start_room) {
    at_ = route_.nearest_place(world.start.translation(), start_room.name);
    legs_.push_back({place(at_), ""});
    send();
  }

  void reached() {
    const Leg leg = legs_[next_];
    if (!leg.enter_room.empty()) {
      ctl_.submit(command::set_room(leg.enter_room));
      active_ = world_.find_room(leg.enter_room);
    }
    retries_ = 0;
    ++next_;
    if (next_ == legs_.size()) at_ = route_.plan(at_, legs_);
    send();
  }

  // A person in the way: try again, then give the leg up.
  void failed(const hal::Pose2& truth) {
    if (++retries_ <= 5) return send();
    // A leg given up (people in the way, a bump too many) was not driven: its room change is
    // not announced, the rest of the plan (made from where the leg would have ended) is
    // dropped, and the robot goes back to the nearest place of the room it is in. The host
    // plans with the simulated truth, as an operator would look.
    legs_.resize(next_ + 1);
    at_ = route_.nearest_place(truth.translation(), active_->name);
    legs_.push_back({place(at_), ""});
    retries_ = 0;
    ++next_;
    send();
  }

 private:
  hal::Vec2 place(int i) const { return world_.places[static_cast<std::size_t>(i)].pose.translation(); }
  void send() {
    const hal::Vec2 g = active_->frame.inverse().apply(legs_[next_].to);
    ctl_.submit(command::go_to({g.x, g.y, 0.0}, false, ++id_));
  }

  const hal::sim::World& world_;
  Route route_;
  controller::core::Controller& ctl_;
  const hal::sim::Room* active_;
  std::vector<Leg> legs_;
  std::size_t next_ = 0;
  int at_ = 0;
  std::uint32_t id_ = 0;
  int retries_ = 0;
};

RegistrationRow row_of(const controller::localization::RegistrationResult& r, double distance_m,
                       double correction_m, double error_m) {
  return {distance_m, controller::localization::to_string(r.status), r.recovery, r.score, r.margin,
          r.agreement, r.occupied_fraction, r.deficit_x, r.deficit_y, r.turned_lead, correction_m, error_m};
}

// The run's figures the controller keeps.
void collect(const controller::core::Controller& ctl, double correction_sum, LocalizationRun& res) {
  res.correction_mean_m = res.accepted ? correction_sum / static_cast<double>(res.accepted) : 0.0;
  for (const controller::map::RoomId i : controller::map::rooms(ctl.map()))
    res.rooms.emplace_back(ctl.map().room(i).name.view());
  const controller::localization::LocalizerStats& ls = ctl.localizer().stats();
  res.recoveries = ls.recoveries;
  res.translation_scale = ctl.snapshot().translation_scale;
  res.recovered = ls.recovered;
  res.partial = ls.partial;
  res.adapted_cells = ls.adapted_cells;
  res.adapted_state_changes = ls.adapted_state_changes;
}

// What one event of the run tells: the leg driver's next goal, the registrations' rows and
// tallies, the failsafes' events. s_err: the pose error before the tick.
void record(const Event& e, const hal::sim::Simulator& simulator, LegDriver& driver, double s_err,
            double* correction_sum, LocalizationRun& res) {
  res.failsafes.record(e);
  if (e.type() == EventType::kGoalReached) driver.reached();
  if (e.type() == EventType::kGoalFailed) {
    ++res.goals_failed;
    driver.failed(simulator.truth().pose);
  }
  if (const auto* c = e.get<PoseCorrected>()) {
    ++res.accepted;
    *correction_sum += c->correction_m;
    res.registrations.push_back(row_of(c->registration, simulator.stats().distance_m, c->correction_m, s_err));
  }
  if (const auto* r = e.get<RegistrationRejected>()) {
    ++res.rejected;
    res.registrations.push_back(row_of(r->registration, simulator.stats().distance_m, 0.0, s_err));
  }
}

}  // namespace

LocalizationRun run_localization(const hal::sim::World& world, const LocalizationRunOptions& o) {
  // Build.
  const hal::RobotConfig robot = hal::io::default_robot_config();
  hal::sim::Simulator simulator(world, robot, hal::sim::default_sim_config(), o.seed);
  simulator.set_people_enabled(true);
  controller::core::ControllerOptions options = options_for(world);
  options.localization.enabled = o.localize;
  options.localization.adapt_map = o.adapt;
  if (!o.learn_scale) options.localization.scale_gain = 0.0;
  controller::core::Controller ctl(robot, options);
  RunLoop loop(simulator, ctl);
  const std::unique_ptr<TickObserver> observer = o.observe ? o.observe(ctl) : nullptr;
  loop.observe(observer.get());
  LocalizationRun res;
  const TeachReport taught = load_or_teach(o.db, simulator, loop);
  res.loaded = taught.loaded;
  simulator.inject_faults(o.faults);
  const std::uint64_t collisions_before = simulator.stats().collisions;
  const hal::sim::Layout* layout = nullptr;
  if (!o.layout.empty()) {
    simulator.apply_layout(o.layout);
    layout = world.find_layout(o.layout);
  }

  // The robot starts at a known pose: the operator tells it where it is.
  const hal::sim::Room* start_room = world.room_at(world.start.translation());
  if (!start_room) throw std::runtime_error(world.source + ": the start is in no room");
  put_down(simulator, world.start);
  ctl.submit(command::set_pose(start_room->frame.inverse() * world.start, start_room->name));
  LegDriver driver(world, layout, o.seed, *start_room, ctl);

  // Run, sampling the error every tick.
  double correction_sum = 0.0;
  const std::uint64_t max_ticks = static_cast<std::uint64_t>(o.distance_m / 0.05 / robot.period_s()) + 10000;
  Progress progress(o.localize ? "continuous localization" : "dead reckoning",
                    static_cast<std::uint64_t>(o.distance_m));
  for (std::uint64_t t = 0; t < max_ticks; ++t) {
    // The tick answers the frame the backend holds now: compare with the truth of that moment.
    const hal::Pose2 truth_world = simulator.truth().pose;
    const double s_err = res.samples.empty() ? 0.0 : res.samples.back().trans_err_m;
    loop.step([&](const Event& e) { record(e, simulator, driver, s_err, &correction_sum, res); });
    const controller::core::Snapshot& s = ctl.snapshot();
    if (!s.active_room.valid()) continue;
    const hal::sim::Room* room = world.find_room(ctl.map().room(s.active_room).name.view());
    if (!room)  // a stored map's room the world lacks: no truth to compare with
      throw std::runtime_error(world.source + ": has no room '" +
                               std::string(ctl.map().room(s.active_room).name.view()) +
                               "', the active room of the loaded map");
    const hal::Pose2 truth = room->frame.inverse() * truth_world;
    const hal::Pose2& est = s.odometry.pose;
    const double d = simulator.stats().distance_m;
    res.samples.push_back({d, std::hypot(est.x - truth.x, est.y - truth.y),
                           hal::rad_to_deg(hal::wrap_angle(est.theta - truth.theta)), s.active_room.value,
                           s.translation_scale});
    progress.update(static_cast<std::uint64_t>(d));
    if (d >= o.distance_m) break;
  }
  res.distance_m = simulator.stats().distance_m;
  if (observer) observer->finish();
  res.collisions = simulator.stats().collisions - collisions_before;
  collect(ctl, correction_sum, res);
  // What the map learned outlives the run: the adapted room grids go back to the database.
  if (o.localize && o.adapt && res.loaded)
    save_room_grids(o.db, RunInfo{world.name, o.seed, "localize --adapt on"}, ctl, taught.map_generation);
  return res;
}

}  // namespace magellan::host::sim

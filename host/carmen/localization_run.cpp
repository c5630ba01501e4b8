#include "host/carmen/localization_run.hpp"

#include <cmath>

#include "host/carmen/log_player.hpp"

namespace magellan::host::carmen {

namespace command = controller::core::command;
using controller::core::Event;
using controller::core::PoseCorrected;
using controller::core::RegistrationRejected;

void check(const LocalizationRunOptions& o, const controller::base::OptionCheck& c) {
  c.nested("track", o.track);
  hal::carmen::check(o.noise);
}

CarmenLocalization run_localization(const hal::carmen::CarmenLog& log, const LocalizationRunOptions& o,
                                    const std::function<void(int, int)>& progress) {
  controller::base::validate(o, "carmen localize option");
  const controller::core::ControllerOptions defaults;
  const Track track = make_track(log, defaults.grid.resolution_m, o.track);
  controller::core::ControllerOptions options = options_for(track, 0, 0);
  options.localization.enabled = o.localize;
  if (!o.learn_scale) options.localization.scale_gain = 0.0;
  const hal::RobotConfig robot = hal::carmen::robot_config(log);
  controller::core::Controller ctl(robot, options);
  LogPlayer player(log, robot, ctl);
  CarmenLocalization res;
  res.room_width = track.room.width;
  res.room_height = track.room.height;
  res.timestamps = hal::carmen::timestamps_usable(log);
  if (o.localize) res.taught_scans = teach_room(player, track, track.new_runs());

  // The run: the operator's pose at the first scan, then the log with noisy odometry.
  hal::carmen::CarmenBackendOptions b;
  b.noise = o.noise;
  b.seed = o.seed;
  player.start(0, b);
  player.submit(command::set_pose(track.poses.front(), kRoomName));
  double correction_sum = 0.0;
  const int last = track.scans() - 1;
  const auto sink = [&](const Event& e) {
    if (const auto* c = e.get<PoseCorrected>()) ++res.accepted, correction_sum += c->correction_m;
    if (e.get<RegistrationRejected>()) ++res.rejected;
  };
  for (;;) {
    // The tick answers the frame the backend holds now: compare with that scan's truth.
    const int scan = player.backend().scan();
    player.step(sink);
    if (scan < 0) continue;
    const controller::core::Snapshot& s = ctl.snapshot();
    const hal::Pose2& est = s.odometry.pose;
    const hal::Pose2& truth = track.poses[static_cast<std::size_t>(scan)];
    res.samples.push_back({scan, track.distance_m[static_cast<std::size_t>(scan)],
                           std::hypot(est.x - truth.x, est.y - truth.y),
                           hal::rad_to_deg(hal::wrap_angle(est.theta - truth.theta)),
                           !track.new_ground[static_cast<std::size_t>(scan)], s.translation_scale});
    if (progress) progress(scan + 1, last + 1);
    if (scan == last) break;
  }
  res.distance_m = track.distance_m.back();
  const controller::localization::LocalizerStats& ls = ctl.localizer().stats();
  res.recoveries = ls.recoveries;
  res.recovered = ls.recovered;
  res.partial = ls.partial;
  res.translation_scale = ctl.snapshot().translation_scale;
  res.correction_mean_m = res.accepted ? correction_sum / static_cast<double>(res.accepted) : 0.0;
  return res;
}

}  // namespace magellan::host::carmen

#include "host/carmen/recognition_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/base/units.hpp"
#include "host/carmen/log_player.hpp"

namespace magellan::host::carmen {

namespace command = controller::core::command;
using controller::core::Event;
using controller::core::EventType;
using controller::core::Recognized;
using controller::recognition::RecognitionStatus;

namespace {

double gap(const Track& t, int a, int b) {
  const hal::Pose2& p = t.poses[static_cast<std::size_t>(a)];
  const hal::Pose2& q = t.poses[static_cast<std::size_t>(b)];
  return std::hypot(p.x - q.x, p.y - q.y);
}

Window window_at(const Track& t, int c, const RecognitionRunOptions& o) {
  const double half = 0.5 * o.window_m;
  const auto d = [&](int i) { return t.distance_m[static_cast<std::size_t>(i)]; };
  Window w{c, c, c};
  while (w.first > 0 && c - w.first < o.max_side_scans && d(c) - d(w.first - 1) <= half) --w.first;
  while (w.last + 1 < t.scans() && w.last - c < o.max_side_scans && d(w.last + 1) - d(c) <= half) ++w.last;
  return w;
}

bool overlap(const Window& a, const Window& b) { return a.first <= b.last && b.first <= a.last; }

std::string place_name(int i) {
  std::string n = "p";  // appended, not concatenated: GCC 12 warns falsely on "p" + string (bug 105329)
  n += std::to_string(i + 1);
  return n;
}

}  // namespace

void check(const RecognitionRunOptions& o, const controller::base::OptionCheck& c) {
  c.range("place_spacing_m", o.place_spacing_m, 0.7, 100.0);  // beyond the recognizer's +-5 cells
  c.range("window_m", o.window_m, 0.0, 100.0);
  c.range("trial_radius_m", o.trial_radius_m, 0.0, 10.0);
  c.range("max_side_scans", o.max_side_scans, 0, 1024);
  c.nested("track", o.track);
  hal::carmen::check(o.noise);
}

std::vector<Window> plan_places(const Track& t, const RecognitionRunOptions& o) {
  std::vector<Window> places;
  double last = -1e300;
  for (int i = 0; i < t.scans(); ++i) {
    if (!t.new_ground[static_cast<std::size_t>(i)] || t.distance_m[static_cast<std::size_t>(i)] - last < o.place_spacing_m)
      continue;
    // A turn on the spot or a U-turn brings the robot back past a place it just taught.
    const bool near = std::any_of(places.begin(), places.end(),
                                  [&](const Window& p) { return gap(t, p.scan, i) < 0.5 * o.place_spacing_m; });
    if (near) continue;
    places.push_back(window_at(t, i, o));
    last = t.distance_m[static_cast<std::size_t>(i)];
  }
  return places;
}

std::vector<CarmenTrial> plan_trials(const Track& t, const std::vector<Window>& places,
                                     const RecognitionRunOptions& o) {
  // A pass is a run of scans within pass_radius of the place; the one the place was taught on
  // is not a trial.
  const double pass_radius = std::max(2.0, 0.5 * o.window_m);
  std::vector<CarmenTrial> trials;
  for (int p = 0; p < static_cast<int>(places.size()); ++p) {
    const Window& place = places[static_cast<std::size_t>(p)];
    int j = place.scan;
    while (j < t.scans() && gap(t, place.scan, j) <= pass_radius) ++j;  // the teaching pass
    while (j < t.scans()) {
      if (gap(t, place.scan, j) > pass_radius) {
        ++j;
        continue;
      }
      int best = j;
      for (; j < t.scans() && gap(t, place.scan, j) <= pass_radius; ++j)
        if (gap(t, place.scan, j) < gap(t, place.scan, best)) best = j;
      const Window w = window_at(t, best, o);
      if (gap(t, place.scan, best) > o.trial_radius_m || overlap(w, place)) continue;
      CarmenTrial trial;
      trial.place = p;
      trial.window = w;
      trial.offset_m = gap(t, place.scan, best);
      trial.heading_change_deg = hal::rad_to_deg(hal::wrap_angle(
          t.poses[static_cast<std::size_t>(best)].theta - t.poses[static_cast<std::size_t>(place.scan)].theta));
      trial.truth = t.poses[static_cast<std::size_t>(best)];
      trials.push_back(trial);
    }
  }
  std::sort(trials.begin(), trials.end(),
            [](const CarmenTrial& a, const CarmenTrial& b) { return a.window.scan < b.window.scan; });
  return trials;
}

namespace {

controller::core::Stretch stretch_of(const Window& w) { return {w.last - w.first + 1, w.scan - w.first}; }

std::uint64_t periods_of(LogPlayer& player, const Window& w) {
  const std::vector<std::uint64_t>& s = player.backend().schedule();
  return s[static_cast<std::size_t>(w.last)] - s[static_cast<std::size_t>(w.first)] + 20000;
}

hal::carmen::CarmenBackendOptions backend_options(const RecognitionRunOptions& o, int scan) {
  hal::carmen::CarmenBackendOptions b;
  b.noise = o.noise;
  b.seed = o.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(scan);  // one stream per stretch
  return b;
}

// Recognizes over the trial's stretch; the matching time is the wall time of the ticks that
// began with the recognition job running.
void try_one(LogPlayer& player, CarmenTrial& t, const RecognitionRunOptions& o) {
  player.start(static_cast<std::size_t>(t.window.first), backend_options(o, t.window.first));
  player.submit(command::recognize_over(stretch_of(t.window)));
  double seconds = 0.0;
  const Event e = player.run_until([](const Event& ev) { return ev.type() == EventType::kRecognized; },
                                   periods_of(player, t.window), nullptr, [&](bool job_ran) {
                                     if (job_ran) seconds += player.loop().last_tick_seconds();
                                   });
  const Recognized& r = *e.get<Recognized>();
  t.status = r.result.status;
  t.match_ms = seconds * 1e3;
  t.evaluations = static_cast<double>(r.result.evaluations);
  t.score = r.result.score;
  t.margin = r.result.margin;
  t.agreement = r.result.agreement;
  t.deficit_x = r.result.deficit_x;
  t.deficit_y = r.result.deficit_y;
  if (!r.result.place.valid()) return;
  t.answer = std::string(r.place_name.view());
  t.right_place = t.answer == place_name(t.place);
  t.estimate = r.result.pose_in_room;
  t.trans_err_m = std::hypot(t.estimate.x - t.truth.x, t.estimate.y - t.truth.y);
  t.rot_err_deg = std::abs(hal::rad_to_deg(hal::wrap_angle(t.estimate.theta - t.truth.theta)));
  t.correct = t.right_place && t.status == RecognitionStatus::kRecognized &&
              t.trans_err_m <= controller::base::inches(6) && t.rot_err_deg <= 3.0;
}

}  // namespace

RecognitionRun run_recognition(const hal::carmen::CarmenLog& log, const RecognitionRunOptions& o,
                               const std::function<void(int, int)>& progress) {
  controller::base::validate(o, "carmen recognize option");
  const controller::core::ControllerOptions defaults;
  const Track track = make_track(log, defaults.grid.resolution_m, o.track);
  RecognitionRun run;
  run.scans = track.scans();
  run.timestamps = hal::carmen::timestamps_usable(log);
  run.places = plan_places(track, o);
  run.trials = plan_trials(track, run.places, o);
  int held = 0;
  for (const Window& w : run.places) held = std::max(held, w.scan - w.first);
  for (const CarmenTrial& t : run.trials) held = std::max(held, t.window.scan - t.window.first);

  const hal::RobotConfig robot = hal::carmen::robot_config(log);
  controller::core::ControllerOptions options = options_for(track, static_cast<int>(run.places.size()), held);
  options.recognition.profile_cells = o.corridor_profile ? 2 : 0;
  controller::core::Controller ctl(robot, options);
  LogPlayer player(log, robot, ctl);
  const int total = static_cast<int>(run.places.size() + run.trials.size());
  // Teach: the operator gives the pose where each place's stretch begins.
  for (std::size_t i = 0; i < run.places.size(); ++i) {
    const Window& w = run.places[i];
    // Taught at the corrected poses, as the room grid is: the operator's word for the pose at
    // every scan of the stretch, as a sweep's is for the spot it is taken at.
    player.start(static_cast<std::size_t>(w.first), {});
    player.submit(command::set_pose(track.poses[static_cast<std::size_t>(w.first)], kRoomName));
    player.submit(command::teach_place_over(place_name(static_cast<int>(i)), kRoomName, stretch_of(w)));
    player.run_until([](const Event& e) { return e.type() == EventType::kPlaceTaught; }, periods_of(player, w));
    if (progress) progress(static_cast<int>(i + 1), total);
  }
  for (std::size_t i = 0; i < run.trials.size(); ++i) {
    try_one(player, run.trials[i], o);
    if (progress) progress(static_cast<int>(run.places.size() + i + 1), total);
  }
  return run;
}

}  // namespace magellan::host::carmen

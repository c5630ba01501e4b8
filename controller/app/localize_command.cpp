// `magellan localize`: teaches the world (or loads its map from --db), starts the robot at a
// known pose and drives random waypoints through the rooms for a given distance -- crossing between rooms through their
// doorways and announcing each room change by name, as navigation does when it traverses a
// gateway link -- twice from the same seed: with continuous localization (paper 2.4) and
// with dead reckoning alone. Reports the pose error against the simulated truth in the
// active room's frame.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "controller/app/commands.hpp"
#include "controller/app/map_db.hpp"
#include "controller/app/report.hpp"
#include "controller/app/teaching.hpp"
#include "hal/rng.hpp"
#include "hal/sim/world_geometry.hpp"

namespace magellan::app {

namespace {

using controller::core::Command;
using controller::core::CommandType;
using controller::core::Event;
using controller::core::EventType;
using controller::core::Name;

struct LocalizeArgs {
  std::string world = "ncarai";
  double distance_m = 200.0;
  std::string layout;
  std::string adapt = "off";
  std::string learn_scale = "on";
  std::uint64_t seed = 1;
  std::string json;
  std::string csv;
  std::string registrations;
  std::string db = "magellan.db";
};

// Half the width of the clear corridor a random leg needs.
constexpr double kLegHalfWidth_m = 0.45;

// A goal of the drive: a world point and, when reaching it crosses into another room, the
// room to announce on arrival.
struct Leg {
  hal::Vec2 to;
  std::string enter_room;  // empty: same room
};

// Picks legs: from place to place over the world's links (through doorways), with detours to
// random clear points of the room in between.
class Route {
 public:
  Route(const sim::World& w, const sim::Layout* layout, std::uint64_t seed)
      : w_(w), solids_(sim::solid_segments(w, sim::arranged_furniture(w, layout))), rng_(seed) {}

  bool clear(hal::Vec2 a, hal::Vec2 b) const {
    return sim::corridor_clearance(solids_, {a, b}) >= kLegHalfWidth_m;
  }
  // The place nearest p in `room` reachable by a clear straight leg (or nearest at all).
  int nearest_place(hal::Vec2 p, const std::string& room) const {
    int best = -1;
    double best_d = 1e9;
    for (std::size_t i = 0; i < w_.places.size(); ++i) {
      const sim::Place& pl = w_.places[i];
      if (pl.room != room) continue;
      const double d = (pl.pose.translation() - p).norm() + (clear(p, pl.pose.translation()) ? 0 : 100);
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    return best;
  }
  // Appends the legs from place `at` onwards; returns the place the legs end at.
  int plan(int at, std::vector<Leg>& legs) {
    const sim::Place& p = w_.places[static_cast<std::size_t>(at)];
    const hal::Vec2 from = p.pose.translation();
    if (rng_.uniform() < 0.5) {  // a detour to a random clear point of the room
      const sim::Room* room = w_.find_room(p.room);
      for (int attempt = 0; attempt < 400; ++attempt) {
        const hal::Vec2 q{rng_.uniform(-7.0, 7.0), rng_.uniform(-7.0, 7.0)};
        const hal::Vec2 qw = room->frame.apply(q);
        if (!room->contains(qw) || sim::clearance(solids_, qw) < 0.5 || (qw - from).norm() < 1.0 ||
            !clear(from, qw))
          continue;
        const int back = nearest_place(qw, p.room);
        if (!clear(qw, w_.places[static_cast<std::size_t>(back)].pose.translation())) continue;
        legs.push_back({qw, ""});
        legs.push_back({w_.places[static_cast<std::size_t>(back)].pose.translation(), ""});
        return back;
      }
    }
    std::vector<int> next;
    for (const sim::Link& l : w_.links) {
      if (l.from == p.name) next.push_back(w_.place_index(l.to));
      if (l.bidirectional && l.to == p.name) next.push_back(w_.place_index(l.from));
    }
    if (next.empty()) return at;
    const int n = next[rng_.below(next.size())];
    const sim::Place& q = w_.places[static_cast<std::size_t>(n)];
    if (q.room != p.room) {  // through the doorway: announce the room at its middle
      legs.push_back({(from + q.pose.translation()) * 0.5, q.room});
      legs.push_back({q.pose.translation(), ""});
    } else {
      legs.push_back({q.pose.translation(), ""});
    }
    return n;
  }

 private:
  const sim::World& w_;
  std::vector<hal::Segment> solids_;
  hal::Rng rng_;
};

struct Sample {
  double distance_m;
  double trans_err_m;
  double heading_err_deg;  // estimate minus truth, signed
  int room;                // the controller's active room (index into its map)
  double scale;            // the encoders' translation scale in use
};

// One registration as the controller reported it.
struct RegistrationRow {
  double distance_m;
  const char* status;
  bool recovery;
  int score, margin;
  double agreement, occupied_fraction;
  int deficit_x, deficit_y;  // the profile's lead over slides along the room's x and y
  int turned_lead;           // ... and over the turned samples
  double correction_m;  // applied at the robot (0 when rejected)
  double error_m;       // the pose error against the truth just before
};

struct RunResult {
  std::vector<Sample> samples;
  std::uint64_t accepted = 0, rejected = 0, goals_failed = 0;
  std::uint64_t recoveries = 0, recovered = 0, partial = 0, adapted_cells = 0, adapted_state_changes = 0;
  double translation_scale = 1.0;  // learned by continuous localization
  bool loaded = false;  // the map came from --db
  std::vector<std::string> rooms;  // the controller's room names, by index
  std::vector<RegistrationRow> registrations;
  double correction_mean_m = 0.0;
  double distance_m = 0.0;
  double end_error_m() const { return samples.empty() ? 0.0 : samples.back().trans_err_m; }
};

RunResult run_once(const LocalizeArgs& a, const sim::World& world, bool localize) {
  const hal::RobotConfig robot = hal::default_robot_config();
  sim::Simulator simulator(world, robot, sim::default_sim_config(), a.seed);
  simulator.set_people_enabled(true);
  controller::core::ControllerOptions options;
  options.localization.enabled = localize;
  options.localization.adapt_map = a.adapt == "on";
  if (a.learn_scale == "off") options.localization.scale_gain = 0.0;
  controller::core::Controller ctl(robot, options);
  Host host(simulator, ctl);
  RunResult res;
  res.loaded = load_or_teach(a.db, simulator, ctl, host).loaded;
  const sim::Layout* layout = nullptr;
  if (!a.layout.empty()) {
    simulator.apply_layout(a.layout);
    layout = world.find_layout(a.layout);
  }

  // The robot starts at a known pose: the operator tells it where it is.
  const sim::Room* start_room = world.room_at(world.start.translation());
  if (!start_room) throw std::runtime_error(world.source + ": the start is in no room");
  put_down(simulator, world.start);
  Command set;
  set.type = CommandType::kSetPose;
  set.pose = start_room->frame.inverse() * world.start;
  set.name = Name(start_room->name);
  ctl.submit(set);

  Route route(world, layout, a.seed ^ 0x10CA112Eull);
  std::vector<Leg> legs;
  std::size_t next_leg = 0;
  int at = route.nearest_place(world.start.translation(), start_room->name);
  legs.push_back({world.places[static_cast<std::size_t>(at)].pose.translation(), ""});
  const sim::Room* active = start_room;
  std::uint32_t id = 0;
  int retries = 0;
  auto send = [&] {
    const Leg& leg = legs[next_leg];
    Command go;
    go.type = CommandType::kGoToPose;
    const hal::Vec2 g = active->frame.inverse().apply(leg.to);
    go.pose = {g.x, g.y, 0.0};
    go.id = ++id;
    ctl.submit(go);
  };
  auto advance = [&] {
    const Leg leg = legs[next_leg];
    if (!leg.enter_room.empty()) {
      Command room;
      room.type = CommandType::kSetRoom;
      room.name = Name(leg.enter_room);
      ctl.submit(room);
      active = world.find_room(leg.enter_room);
    }
    retries = 0;
    ++next_leg;
    if (next_leg == legs.size()) at = route.plan(at, legs);
    send();
  };
  // A leg given up (people in the way, a bump too many) was not driven: its room change is
  // not announced, the rest of the plan (made from where the leg would have ended) is
  // dropped, and the robot goes back to the nearest place of the room it is in. The host
  // plans with the simulated truth, as an operator would look; the controller never sees it.
  auto give_up = [&] {
    legs.resize(next_leg + 1);
    at = route.nearest_place(simulator.truth().pose.translation(), active->name);
    legs.push_back({world.places[static_cast<std::size_t>(at)].pose.translation(), ""});
    retries = 0;
    ++next_leg;
    send();
  };
  send();

  double correction_sum = 0.0;
  const std::uint64_t max_ticks = static_cast<std::uint64_t>(a.distance_m / 0.05 / robot.period_s()) + 10000;
  Progress progress(localize ? "continuous localization" : "dead reckoning",
                    static_cast<std::uint64_t>(a.distance_m));
  for (std::uint64_t t = 0; t < max_ticks; ++t) {
    // The tick answers the frame the backend holds now: compare with the truth of that moment.
    const hal::Pose2 truth_world = simulator.truth().pose;
    const double s_err = res.samples.empty() ? 0.0 : res.samples.back().trans_err_m;
    host.step([&](const Event& e) {
      switch (e.type) {
        case EventType::kGoalReached: advance(); break;
        case EventType::kGoalFailed:
          ++res.goals_failed;
          // A person in the way: try again, then give the leg up.
          if (++retries <= 5) send(); else give_up();
          break;
        case EventType::kPoseCorrected:
        case EventType::kRegistrationRejected: {
          const bool ok = e.type == EventType::kPoseCorrected;
          ++(ok ? res.accepted : res.rejected);
          if (ok) correction_sum += e.value;
          const controller::localization::RegistrationResult& r = ctl.localizer().last();
          res.registrations.push_back({simulator.stats().distance_m, controller::localization::to_string(r.status),
                                       r.recovery, r.score, r.margin, r.agreement, r.occupied_fraction,
                                       r.deficit_x, r.deficit_y, r.turned_lead, ok ? e.value : 0.0, s_err});
          break;
        }
        default: break;
      }
    });
    const controller::core::Snapshot& s = ctl.snapshot();
    if (s.active_room < 0) continue;
    const sim::Room* room = world.find_room(ctl.map().room(s.active_room).name.view());
    const hal::Pose2 truth = room->frame.inverse() * truth_world;
    const hal::Pose2& est = s.odometry.pose;
    const double d = simulator.stats().distance_m;
    res.samples.push_back({d, std::hypot(est.x - truth.x, est.y - truth.y),
                           hal::rad_to_deg(hal::wrap_angle(est.theta - truth.theta)), s.active_room,
                           s.translation_scale});
    progress.update(static_cast<std::uint64_t>(d));
    if (d >= a.distance_m) break;
  }
  res.distance_m = simulator.stats().distance_m;
  res.correction_mean_m = res.accepted ? correction_sum / static_cast<double>(res.accepted) : 0.0;
  for (int i = 0; i < ctl.map().room_count(); ++i) res.rooms.emplace_back(ctl.map().room(i).name.view());
  const controller::localization::LocalizerStats& ls = ctl.localizer().stats();
  res.recoveries = ls.recoveries;
  res.translation_scale = ctl.snapshot().translation_scale;
  res.recovered = ls.recovered;
  res.partial = ls.partial;
  res.adapted_cells = ls.adapted_cells;
  res.adapted_state_changes = ls.adapted_state_changes;
  // What the map learned outlives the run: the adapted room grids go back to the database.
  if (localize && options.localization.adapt_map && res.loaded)
    save_room_grids(a.db, world, a.seed, "localize --adapt on", ctl);
  return res;
}

toml::table run_json(const RunResult& r, const Summary& te, const Summary& he) {
  return toml::table{{"trans_err_m", toml::table{{"mean", te.mean}, {"p95", te.p95}, {"max", te.max},
                                                 {"end", r.end_error_m()}}},
                     {"trans_err_in_mean", te.mean * kInchesPerMetre},
                     {"heading_err_deg", toml::table{{"mean", he.mean}, {"max", he.max}}},
                     {"registrations_accepted", static_cast<std::int64_t>(r.accepted)},
                     {"registrations_rejected", static_cast<std::int64_t>(r.rejected)},
                     {"recovery_searches", static_cast<std::int64_t>(r.recoveries)},
                     {"recovery_searches_accepted", static_cast<std::int64_t>(r.recovered)},
                     {"registrations_partial", static_cast<std::int64_t>(r.partial)},
                     {"adapted_cells", static_cast<std::int64_t>(r.adapted_cells)},
                     {"adapted_state_changes", static_cast<std::int64_t>(r.adapted_state_changes)},
                     {"translation_scale", r.translation_scale},
                     {"correction_mean_m", r.correction_mean_m},
                     {"distance_m", r.distance_m},
                     {"goals_failed", static_cast<std::int64_t>(r.goals_failed)}};
}

void run_localize(const LocalizeArgs& a) {
  const sim::World world = sim::load_world(a.world);
  if (!a.layout.empty() && !world.find_layout(a.layout))
    throw std::runtime_error(world.source + ": no layout '" + a.layout + "'");
  const RunResult cl = run_once(a, world, true);
  const RunResult dr = run_once(a, world, false);

  auto stats = [](const RunResult& r, Summary* te, Summary* he) {
    std::vector<double> t, h;
    for (const Sample& s : r.samples) t.push_back(s.trans_err_m), h.push_back(std::abs(s.heading_err_deg));
    *te = summarize(t);
    *he = summarize(h);
  };
  Summary cte, che, dte, dhe;
  stats(cl, &cte, &che);
  stats(dr, &dte, &dhe);

  std::cout << (cl.loaded ? "map loaded from " + a.db : std::string("map taught in memory"))
            << '\n';
  std::cout << "magellan localize: world " << world.name << ", layout "
            << (a.layout.empty() ? "as taught" : a.layout) << ", adapt " << a.adapt << ", seed "
            << a.seed << ", learn scale " << a.learn_scale << ", people on, " << fixed(cl.distance_m, 1) << " m driven\n\n";
  Table t({"figure", "continuous localization", "dead reckoning"});
  auto both = [&](const std::string& name, double c, double d, int dec) {
    t.row({name, fixed(c, dec), fixed(d, dec)});
  };
  both("translation error mean, m", cte.mean, dte.mean, 3);
  both("translation error p95, m", cte.p95, dte.p95, 3);
  both("translation error max, m", cte.max, dte.max, 3);
  both("translation error mean, in", cte.mean * kInchesPerMetre, dte.mean * kInchesPerMetre, 1);
  both("translation error p95, in", cte.p95 * kInchesPerMetre, dte.p95 * kInchesPerMetre, 1);
  both("translation error max, in", cte.max * kInchesPerMetre, dte.max * kInchesPerMetre, 1);
  both("translation error at the end, in", cl.end_error_m() * kInchesPerMetre,
       dr.end_error_m() * kInchesPerMetre, 1);
  both("heading error mean, deg", che.mean, dhe.mean, 2);
  both("heading error max, deg", che.max, dhe.max, 2);
  t.row({"registrations accepted / rejected",
         std::to_string(cl.accepted) + " / " + std::to_string(cl.rejected),
         std::to_string(dr.accepted) + " / " + std::to_string(dr.rejected)});
  t.row({"... of the accepted, partial (one axis)", std::to_string(cl.partial), "-"});
  t.row({"recovery searches (accepted)",
         std::to_string(cl.recoveries) + " (" + std::to_string(cl.recovered) + ")", "-"});
  t.row({"mean correction, in", fixed(cl.correction_mean_m * kInchesPerMetre, 2), "-"});
  t.row({"translation scale learned", fixed(cl.translation_scale, 4), "-"});
  if (a.adapt == "on") {
    t.row({"room grid cell updates by adaptation", std::to_string(cl.adapted_cells), "-"});
    t.row({"... that changed a cell's state", std::to_string(cl.adapted_state_changes), "-"});
  }
  both("distance driven, m", cl.distance_m, dr.distance_m, 1);
  t.row({"goals failed (retried)", std::to_string(cl.goals_failed), std::to_string(dr.goals_failed)});
  std::cout << t.render();
  if (a.adapt == "on")
    std::cout << (cl.loaded ? "adapted room grids written to " + a.db + "\n"
                            : "the map was taught in memory (" + a.db +
                                  " holds none): the adapted room grids were not kept\n");

  if (!a.csv.empty()) {
    std::ofstream f(a.csv);
    if (!f) throw std::runtime_error("cannot write " + a.csv);
    f << "mode,distance_m,trans_err_m,trans_err_in,heading_err_deg,room,translation_scale\n";  // heading: estimate - truth
    auto rows = [&](const char* mode, const RunResult& r) {
      double next = 0.0;
      for (const Sample& s : r.samples) {
        if (s.distance_m < next) continue;
        next = s.distance_m + 0.5;
        f << mode << ',' << s.distance_m << ',' << s.trans_err_m << ','
          << s.trans_err_m * kInchesPerMetre << ',' << s.heading_err_deg << ','
          << r.rooms[static_cast<std::size_t>(s.room)] << ',' << s.scale << '\n';
      }
    };
    rows("cl", cl);
    rows("dead_reckoning", dr);
    std::cout << "wrote " << a.csv << '\n';
  }
  if (!a.registrations.empty()) {
    std::ofstream f(a.registrations);
    if (!f) throw std::runtime_error("cannot write " + a.registrations);
    f << "distance_m,status,recovery,score,margin,agreement,occupied_fraction,deficit_x,deficit_y,"
         "turned_lead,correction_in,error_before_in\n";
    for (const RegistrationRow& r : cl.registrations)
      f << r.distance_m << ',' << r.status << ',' << (r.recovery ? 1 : 0) << ',' << r.score << ','
        << r.margin << ',' << r.agreement << ',' << r.occupied_fraction << ',' << r.deficit_x
        << ',' << r.deficit_y << ',' << r.turned_lead << ',' << r.correction_m * kInchesPerMetre << ','
        << r.error_m * kInchesPerMetre << '\n';
    std::cout << "wrote " << a.registrations << '\n';
  }
  if (!a.json.empty()) {
    toml::table j{{"world", world.name},
                  {"layout", a.layout.empty() ? std::string("taught") : a.layout},
                  {"adapt", a.adapt},
                  {"learn_scale", a.learn_scale},
                  {"seed", static_cast<std::int64_t>(a.seed)},
                  {"distance_m", a.distance_m},
                  {"cl", run_json(cl, cte, che)},
                  {"dead_reckoning", run_json(dr, dte, dhe)}};
    write_json(a.json, j);
    std::cout << "wrote " << a.json << '\n';
  }
}

}  // namespace

void add_localize_command(CLI::App& app) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "localize",
      "Teach the world (or load its map from --db), then drive random waypoints through its\n"
      "rooms, crossing doorways, with people walking, twice from the same seed -- with\n"
      "continuous localization (short-term grids registered on the room grids, paper 2.4) and\n"
      "with dead reckoning alone -- and report the pose error against the simulated truth.");
  cmd->add_option("--world", args->world, "World file, or a built-in world: ncarai, stanford")->capture_default_str();
  cmd->add_option("--distance", args->distance_m, "Distance to drive, metres")
      ->capture_default_str()->check(CLI::Range(1.0, 1e6));
  cmd->add_option("--layout", args->layout, "Furniture layout applied after teaching (e.g. rearranged)");
  cmd->add_option("--adapt", args->adapt, "Map adaptation: fuse accepted short-term grids into the room grid")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--learn-scale", args->learn_scale,
                  "Learn the encoders' translation scale from the corrections")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--seed", args->seed, "Seed of the simulator and of the route")->capture_default_str();
  cmd->add_option("--db", args->db,
                  "Load the taught map from this database when it exists (else teach in memory); "
                  "with --adapt on the adapted room grids are written back to it")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Also write the figures as JSON to this file");
  cmd->add_option("--csv", args->csv, "Write the error against distance travelled as CSV to this file");
  cmd->add_option("--registrations", args->registrations,
                  "Write every registration of the continuous-localization run (status, score, "
                  "margin, agreement, the profile's leads over slides along x and y and over "
                  "turns, correction, the error before it) as CSV to this file");
  cmd->callback([args] { run_localize(*args); });
}

}  // namespace magellan::app

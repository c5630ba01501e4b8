// `magellan recognize`: teaches the world, then per trial puts the robot down near a random
// place with a heading error (paper mode: up to +-5 deg, as the paper needed; global mode:
// anywhere in 360 deg), sweeps, recognizes, and scores the answer against the simulated truth.
#include <chrono>
#include <cmath>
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
using controller::recognition::Matcher;
using controller::recognition::RecognitionStatus;

struct RecognizeArgs {
  std::string world = "ncarai";
  int trials = 50;
  std::string mode = "global";
  std::string matcher = "fast";
  std::string people = "on";
  std::uint64_t seed = 1;
  double offset_m = 0.5;
  std::string json;
  std::string csv;
  std::string db = "magellan.db";
};

struct Trial {
  bool correct = false;
  bool right_place = false;
  double trans_err_m = 0.0;
  double rot_err_deg = 0.0;
  double match_ms = 0.0;
  double evaluations = 0.0;
  double sweep_s = 0.0;
  RecognitionStatus status = RecognitionStatus::kNoPlaces;
  std::string place;      // where the robot was put down
  std::string answer;     // the place answered ("" for none)
  hal::Pose2 truth;       // in the place's room frame
  hal::Pose2 estimate;    // in the answered place's room frame
  int score = 0;
  int margin = 0;
};

// A random pose near a place that the robot fits at: within offset of the centre, clear of
// walls and furniture, inside the place's room.
hal::Pose2 trial_pose(const sim::World& w, const sim::Place& p, double offset, bool global,
                      hal::Rng& rng) {
  const auto solids = sim::solid_segments(w, sim::arranged_furniture(w, nullptr));
  const sim::Room* room = w.find_room(p.room);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double r = offset * std::sqrt(rng.uniform());
    const double a = rng.uniform(-hal::kPi, hal::kPi);
    const hal::Vec2 c = p.pose.translation() + hal::unit(a) * r;
    if (sim::clearance(solids, c) < sim::kSpotClearance_m || !room->contains(c)) continue;
    const double heading = global ? rng.uniform(-hal::kPi, hal::kPi)
                                  : p.pose.theta + hal::deg_to_rad(rng.uniform(-5.0, 5.0));
    return {c.x, c.y, hal::wrap_angle(heading)};
  }
  return p.pose;
}

void report(const RecognizeArgs& a, const sim::World& world, const TeachReport& taught,
            const std::vector<Trial>& trials) {
  std::vector<double> te, re, ms, ev, sw;
  int correct = 0, right_place = 0, unknown = 0, ambiguous = 0;
  for (const Trial& t : trials) {
    correct += t.correct;
    right_place += t.right_place;
    unknown += t.status == RecognitionStatus::kUnknown;
    ambiguous += t.status == RecognitionStatus::kAmbiguous;
    if (t.right_place) {
      te.push_back(t.trans_err_m);
      re.push_back(t.rot_err_deg);
    }
    ms.push_back(t.match_ms);
    ev.push_back(t.evaluations);
    sw.push_back(t.sweep_s);
  }
  const Summary st = summarize(te), sr = summarize(re), sm = summarize(ms), se = summarize(ev),
                ss = summarize(sw);
  const int n = static_cast<int>(trials.size());
  std::cout << "magellan recognize: world " << world.name << ", mode " << a.mode << ", matcher "
            << a.matcher << ", people " << a.people << ", seed " << a.seed << "\n"
            << (taught.viewpoints > 0
                    ? "taught " + std::to_string(taught.rooms) + " rooms from " +
                          std::to_string(taught.viewpoints) + " viewpoints and " +
                          std::to_string(taught.places) + " places (" +
                          fixed(taught.sweep_seconds_mean, 1) + " s simulated per sweep)"
                    : "map of " + std::to_string(taught.rooms) + " rooms and " +
                          std::to_string(taught.places) + " places loaded from " + a.db)
            << "\n\n";
  Table t({"figure", "median", "p95", "max"});
  t.row({"translation error (right place), m", fixed(st.median, 3), fixed(st.p95, 3), fixed(st.max, 3)});
  t.row({"translation error (right place), in", fixed(st.median * kInchesPerMetre, 1),
         fixed(st.p95 * kInchesPerMetre, 1), fixed(st.max * kInchesPerMetre, 1)});
  t.row({"heading error (right place), deg", fixed(sr.median, 2), fixed(sr.p95, 2), fixed(sr.max, 2)});
  t.row({"matching time, ms", fixed(sm.median, 1), fixed(sm.p95, 1), fixed(sm.max, 1)});
  t.row({"evaluations", fixed(se.median, 0), fixed(se.p95, 0), fixed(se.max, 0)});
  t.row({"sweep, simulated s", fixed(ss.median, 1), fixed(ss.p95, 1), fixed(ss.max, 1)});
  std::cout << t.render() << '\n';
  const double rate = n ? static_cast<double>(correct) / n : 0.0;
  std::cout << "correct " << correct << " / " << n << " (" << fixed(100.0 * rate, 1)
            << " %): right place " << right_place << ", answered unknown " << unknown
            << ", ambiguous " << ambiguous << "\n";

  if (!a.json.empty()) {
    toml::table j{{"world", world.name},
                  {"mode", a.mode},
                  {"matcher", a.matcher},
                  {"people", a.people},
                  {"seed", static_cast<std::int64_t>(a.seed)},
                  {"trials", n},
                  {"correct", correct},
                  {"right_place", right_place},
                  {"unknown", unknown},
                  {"ambiguous", ambiguous},
                  {"success_rate", rate},
                  {"trans_err_m", summary_json(st)},
                  {"rot_err_deg", summary_json(sr)},
                  {"trans_err_in_median", st.median * kInchesPerMetre},
                  {"match_ms_median", sm.median},
                  {"evaluations_median", se.median},
                  {"sweep_s_median", ss.median}};
    write_json(a.json, j);
    std::cout << "wrote " << a.json << '\n';
  }
  if (!a.csv.empty()) {
    std::ofstream f(a.csv);
    if (!f) throw std::runtime_error("cannot write " + a.csv);
    f << "trial,place,true_x_m,true_y_m,true_theta_deg,answer,status,x_m,y_m,theta_deg,"
         "trans_err_in,rot_err_deg,correct,score,margin,match_ms,evaluations\n";
    for (std::size_t i = 0; i < trials.size(); ++i) {
      const Trial& t = trials[i];
      f << i + 1 << ',' << t.place << ',' << t.truth.x << ',' << t.truth.y << ','
        << hal::rad_to_deg(t.truth.theta) << ',' << t.answer << ','
        << controller::recognition::to_string(t.status) << ',' << t.estimate.x << ','
        << t.estimate.y << ',' << hal::rad_to_deg(t.estimate.theta) << ','
        << t.trans_err_m * kInchesPerMetre << ',' << t.rot_err_deg << ',' << t.correct << ','
        << t.score << ',' << t.margin << ',' << t.match_ms << ',' << t.evaluations << '\n';
    }
    if (!f) throw std::runtime_error("error writing " + a.csv);
    std::cout << "wrote " << a.csv << '\n';
  }
}

void run_recognize(const RecognizeArgs& a) {
  const bool global = a.mode == "global";
  sim::World world = sim::load_world(a.world);
  const hal::RobotConfig robot = hal::default_robot_config();
  sim::Simulator simulator(world, robot, sim::default_sim_config(), a.seed);
  simulator.set_people_enabled(a.people == "on");
  controller::core::ControllerOptions options;
  options.recognition.matcher = a.matcher == "paper" ? Matcher::kPaper : Matcher::kFast;
  controller::core::Controller ctl(robot, options);
  Host host(simulator, ctl);

  const TeachReport taught = load_or_teach(a.db, simulator, ctl, host);
  if (taught.loaded) std::cout << "loaded the taught map from " << a.db << '\n';

  hal::Rng rng(a.seed ^ 0x5EC0A11EDull);
  std::vector<Trial> trials;
  Progress progress("recognizing", static_cast<std::uint64_t>(a.trials));
  for (int i = 0; i < a.trials; ++i) {
    const sim::Place& place = world.places[rng.below(world.places.size())];
    const hal::Pose2 truth = trial_pose(world, place, a.offset_m, global, rng);
    put_down(simulator, truth);

    Command c;
    c.type = CommandType::kRecognize;
    c.id = static_cast<std::uint32_t>(i + 1);
    // Paper mode: the heading is known to +-5 deg, so the place grids (taught at the place's
    // heading) are expected unrotated.
    c.use_heading = !global;
    c.heading_prior_rad = 0.0;
    ctl.submit(c);
    Trial t;
    bool done = false;
    Event result;
    // Matching time: the wall time of the ticks the recognition job ran in.
    double match_seconds = 0.0;
    bool recognizing = false;
    run_until(host, [&] {
      if (recognizing) match_seconds += host.last_tick_seconds();
      recognizing = ctl.snapshot().activity == controller::core::Activity::kRecognizing;
      return done;
    }, 20000, [&](const Event& e) {
      if (e.type == EventType::kRecognized) {
        result = e;
        done = true;
      }
    });
    if (!done) throw std::runtime_error("recognition did not finish in trial " + std::to_string(i + 1));
    t.match_ms = match_seconds * 1e3;
    t.sweep_s = ctl.snapshot().sweep_ticks * robot.period_s();
    t.evaluations = static_cast<double>(ctl.snapshot().last_recognition.evaluations);
    t.status = static_cast<RecognitionStatus>(result.status);
    // By name: a map loaded from the database lists its places in another order.
    const sim::Place* got = result.place >= 0 ? world.find_place(result.name.view()) : nullptr;
    t.right_place = got && got->name == place.name;
    t.place = place.name;
    t.truth = to_room_frame(world, place.room, simulator.truth().pose);
    t.score = result.score;
    t.margin = result.margin;
    if (got) {
      t.answer = got->name;
      t.estimate = result.pose;
      const hal::Pose2 truth_room = to_room_frame(world, got->room, simulator.truth().pose);
      t.trans_err_m = std::hypot(result.pose.x - truth_room.x, result.pose.y - truth_room.y);
      t.rot_err_deg = std::abs(hal::rad_to_deg(hal::wrap_angle(result.pose.theta - truth_room.theta)));
    }
    t.correct = t.right_place && t.status == RecognitionStatus::kRecognized &&
                t.trans_err_m <= 6 * 0.0254 && t.rot_err_deg <= 3.0;
    trials.push_back(t);
    progress.update(static_cast<std::uint64_t>(i + 1));
  }
  report(a, world, taught, trials);
}

}  // namespace

void add_recognize_command(CLI::App& app) {
  auto args = std::make_shared<RecognizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "recognize",
      "Teach the world, then run recognition trials from random poses near random places and\n"
      "score them against the simulated truth (correct: right place, within 6 in and 3 deg).");
  cmd->add_option("--world", args->world, "World file, or a built-in world: ncarai, stanford")->capture_default_str();
  cmd->add_option("--trials", args->trials, "Number of trials")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--mode", args->mode, "paper: heading within +-5 deg of the place's, given as a prior; global: any heading")
      ->capture_default_str()->check(CLI::IsMember({"paper", "global"}));
  cmd->add_option("--matcher", args->matcher, "fast: bit-plane branch-and-bound (over 360 deg, or the prior's +-6 deg); paper: the paper's hill climb")
      ->capture_default_str()->check(CLI::IsMember({"paper", "fast"}));
  cmd->add_option("--people", args->people, "People walking through during teaching and trials")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--seed", args->seed, "Seed of the simulator and of the trial poses")->capture_default_str();
  cmd->add_option("--offset", args->offset_m, "Largest distance of a trial pose from the place centre, m")
      ->capture_default_str()->check(CLI::Range(0.0, 3.0));
  cmd->add_option("--json", args->json, "Also write the figures as JSON to this file");
  cmd->add_option("--csv", args->csv,
                  "Also write one row per trial (truth, answer, errors, score, margin, time) as CSV");
  cmd->add_option("--db", args->db,
                  "Load the taught map from this database when it exists (else teach in memory)")
      ->capture_default_str();
  cmd->callback([args] { run_recognize(*args); });
}

}  // namespace magellan::app

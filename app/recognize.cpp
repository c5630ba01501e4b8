// `magellan recognize`: teaches the world (or loads its map from --db), then runs recognition
// trials from random poses near random places and scores them against the simulated truth.
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "hal/io/robot_config_file.hpp"
#include "host/report.hpp"
#include "host/sim/recognition_trials.hpp"
#include "host/sim/teaching.hpp"

namespace magellan::app {

namespace {

using controller::recognition::Matcher;
using controller::recognition::RecognitionStatus;
using host::fixed;
using host::kInchesPerMetre;
using host::Summary;
using host::sim::Trial;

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

// The figures of a set of trials.
struct Figures {
  int n = 0, correct = 0, right_place = 0, unknown = 0, ambiguous = 0;
  Summary trans, rot, match_ms, evaluations, sweep_s;
  double rate() const { return n ? static_cast<double>(correct) / n : 0.0; }
};

Figures figures_of(const std::vector<Trial>& trials) {
  Figures f;
  std::vector<double> te, re, ms, ev, sw;
  for (const Trial& t : trials) {
    f.correct += t.correct;
    f.right_place += t.right_place;
    f.unknown += t.status == RecognitionStatus::kUnknown;
    f.ambiguous += t.status == RecognitionStatus::kAmbiguous;
    if (t.right_place) {
      te.push_back(t.trans_err_m);
      re.push_back(t.rot_err_deg);
    }
    ms.push_back(t.match_ms);
    ev.push_back(t.evaluations);
    sw.push_back(t.sweep_s);
  }
  f.n = static_cast<int>(trials.size());
  f.trans = host::summarize(te);
  f.rot = host::summarize(re);
  f.match_ms = host::summarize(ms);
  f.evaluations = host::summarize(ev);
  f.sweep_s = host::summarize(sw);
  return f;
}

void print(const RecognizeArgs& a, const hal::sim::World& world, const host::sim::TeachReport& taught,
           const Figures& f) {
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
  host::Table t({"figure", "median", "p95", "max"});
  auto row = [&t](const std::string& name, const Summary& s, double scale, int decimals) {
    t.row({name, fixed(s.median * scale, decimals), fixed(s.p95 * scale, decimals), fixed(s.max * scale, decimals)});
  };
  row("translation error (right place), m", f.trans, 1.0, 3);
  row("translation error (right place), in", f.trans, kInchesPerMetre, 1);
  row("heading error (right place), deg", f.rot, 1.0, 2);
  row("matching time, ms", f.match_ms, 1.0, 1);
  row("evaluations", f.evaluations, 1.0, 0);
  row("sweep, simulated s", f.sweep_s, 1.0, 1);
  std::cout << t.render() << '\n';
  std::cout << "correct " << f.correct << " / " << f.n << " (" << fixed(100.0 * f.rate(), 1)
            << " %): right place " << f.right_place << ", answered unknown " << f.unknown
            << ", ambiguous " << f.ambiguous << "\n";
}

void write_json(const RecognizeArgs& a, const hal::sim::World& world, const Figures& f) {
  toml::table j{{"world", world.name},
                {"mode", a.mode},
                {"matcher", a.matcher},
                {"people", a.people},
                {"seed", static_cast<std::int64_t>(a.seed)},
                {"trials", f.n},
                {"correct", f.correct},
                {"right_place", f.right_place},
                {"unknown", f.unknown},
                {"ambiguous", f.ambiguous},
                {"success_rate", f.rate()},
                {"trans_err_m", host::summary_json(f.trans)},
                {"rot_err_deg", host::summary_json(f.rot)},
                {"trans_err_in_median", f.trans.median * kInchesPerMetre},
                {"match_ms_median", f.match_ms.median},
                {"evaluations_median", f.evaluations.median},
                {"sweep_s_median", f.sweep_s.median}};
  host::write_json(a.json, j);
  std::cout << "wrote " << a.json << '\n';
}

void write_csv(const std::string& path, const std::vector<Trial>& trials) {
  std::ostringstream f;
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
  host::write_text(path, f.str());
  std::cout << "wrote " << path << '\n';
}

void run_recognize(const RecognizeArgs& a) {
  check_files({{"--world", world_file(a.world)}, {"--db", a.db}}, {{"--json", a.json}, {"--csv", a.csv}});
  // Build: the world, the simulator, a controller sized for the world, the host loop.
  const hal::sim::World world = hal::sim::load_world(a.world);
  const hal::RobotConfig robot = hal::io::default_robot_config();
  hal::sim::Simulator simulator(world, robot, hal::sim::default_sim_config(), a.seed);
  simulator.set_people_enabled(a.people == "on");
  controller::core::ControllerOptions options = host::sim::options_for(world);
  options.recognition.matcher = a.matcher == "paper" ? Matcher::kPaper : Matcher::kFast;
  controller::core::Controller ctl(robot, options);
  host::RunLoop loop(simulator, ctl);

  // Run: the map, then the trials.
  const host::sim::TeachReport taught = host::sim::load_or_teach(a.db, simulator, loop);
  if (taught.loaded) std::cout << "loaded the taught map from " << a.db << '\n';
  std::vector<Trial> trials;
  {
    host::Progress progress("recognizing", static_cast<std::uint64_t>(a.trials));
    trials = host::sim::run_trials(simulator, loop, {a.trials, a.mode == "global", a.offset_m, a.seed},
                                   [&](int done) { progress.update(static_cast<std::uint64_t>(done)); });
  }

  // Report and write.
  const Figures f = figures_of(trials);
  print(a, world, taught, f);
  if (!a.json.empty()) write_json(a, world, f);
  if (!a.csv.empty()) write_csv(a.csv, trials);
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
  cmd->add_option("--seed", args->seed, "Seed of the simulator and of the trial poses")
      ->capture_default_str()->check(seed_number());
  cmd->add_option("--offset", args->offset_m, "Largest distance of a trial pose from the place centre, m")
      ->capture_default_str()->check(finite_in(0.0, 3.0));
  cmd->add_option("--json", args->json, "Also write the figures as JSON to this file");
  cmd->add_option("--csv", args->csv,
                  "Also write one row per trial (truth, answer, errors, score, margin, time) as CSV");
  cmd->add_option("--db", args->db,
                  "Load the taught map from this database when it exists (else teach in memory)")
      ->capture_default_str();
  cmd->callback([args] { run_recognize(*args); });
}

}  // namespace magellan::app

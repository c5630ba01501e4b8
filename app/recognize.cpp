// `magellan recognize`: teaches the world (or loads its map from --db), then runs recognition
// trials from random poses near random places and scores them against the simulated truth.
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "app/record_option.hpp"
#include "app/fault_options.hpp"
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
  std::string prior = "none";
  std::uint64_t seed = 1;
  double offset_m = 0.5;
  std::string json;
  std::string csv;
  std::string db = "magellan.db";
  std::string record;
  std::vector<std::string> faults;
};

using host::sim::Outcome;

// The figures of a set of trials.
struct Figures {
  int n = 0;
  int outcomes[static_cast<int>(Outcome::kNoPlaces) + 1] = {};
  int best_right = 0;      // trials whose best place is the right one, whatever the status
  int along_covered = 0;   // ... whose error along the least certain axis is within its half-width
  int flat = 0;            // ... reported flat along it (a corridor)
  int resolved = 0;        // ambiguous answers the prior resolved
  int resolved_right = 0;  // ... to the right place
  Summary trans, rot, match_ms, evaluations, sweep_s;
  int count(Outcome o) const { return outcomes[static_cast<int>(o)]; }
  double rate() const { return n ? static_cast<double>(count(Outcome::kCorrect)) / n : 0.0; }
  // Recognized with the right place (whatever the pose error): the errors are over these.
  int right_place() const { return count(Outcome::kCorrect) + count(Outcome::kPoseOff); }
  int ambiguous() const { return count(Outcome::kAmbiguousWithTruth) + count(Outcome::kAmbiguousWithoutTruth); }
};

Figures figures_of(const std::vector<Trial>& trials) {
  Figures f;
  std::vector<double> te, re, ms, ev, sw;
  for (const Trial& t : trials) {
    ++f.outcomes[static_cast<int>(t.outcome)];
    if (t.right_place) {
      ++f.best_right;
      f.along_covered += t.along_covered;
      f.flat += t.result.uncertainty.flat;
    }
    f.resolved += t.result.resolved_by_prior;
    f.resolved_right += t.result.resolved_by_prior && t.right_place;
    if (t.right_place && t.status == RecognitionStatus::kRecognized) {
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
            << a.matcher << ", prior " << a.prior << ", people " << a.people << ", seed " << a.seed << "\n"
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
  host::Table o({"answer", "trials", "share"});
  auto out = [&](const std::string& name, int k) {
    o.row({name, std::to_string(k), fixed(f.n ? 100.0 * k / f.n : 0.0, 1) + " %"});
  };
  out("correct (right place, within 6 in and 3 deg)", f.count(Outcome::kCorrect));
  out("right place, pose farther off", f.count(Outcome::kPoseOff));
  out("WRONG PLACE (recognized)", f.count(Outcome::kWrongPlace));
  out("ambiguous, right place among the candidates", f.count(Outcome::kAmbiguousWithTruth));
  out("ambiguous, right place not among them", f.count(Outcome::kAmbiguousWithoutTruth));
  out("unknown", f.count(Outcome::kUnknown));
  if (f.count(Outcome::kSweepFailed) > 0) out("sweep failed (no answer)", f.count(Outcome::kSweepFailed));
  if (a.prior != "none") out("look-alikes resolved by the prior (of those, right place: " + std::to_string(f.resolved_right) + ")", f.resolved);
  std::cout << o.render() << '\n';
  std::cout << "best place right in " << f.best_right << " trials: error along the least certain axis within the reported half-width in "
            << f.along_covered << " (" << fixed(f.best_right ? 100.0 * f.along_covered / f.best_right : 0.0, 1)
            << " %), flat along it (a corridor) in " << f.flat << "\n";
  std::cout << "correct " << f.count(Outcome::kCorrect) << " / " << f.n << " (" << fixed(100.0 * f.rate(), 1)
            << " %), wrong place " << f.count(Outcome::kWrongPlace) << "\n";
}

// What the failsafes did over the trials, with the faults armed.
struct FailsafeFigures {
  std::vector<hal::sim::Fault> faults;
  host::FailsafeTally tally;
  std::uint64_t collisions = 0;
};

void print_failsafes(const Figures& f, const FailsafeFigures& fs) {
  std::cout << "\nfaults injected: " << fault_list(fs.faults) << "\nfailsafes: " << fs.tally.summary()
            << "; sweeps failed " << f.count(Outcome::kSweepFailed) << "; collisions " << fs.collisions << '\n';
}

void write_json(const RecognizeArgs& a, const hal::sim::World& world, const Figures& f, const FailsafeFigures& fs) {
  toml::table j{{"world", world.name},
                {"mode", a.mode},
                {"matcher", a.matcher},
                {"people", a.people},
                {"prior", a.prior},
                {"seed", static_cast<std::int64_t>(a.seed)},
                {"trials", f.n},
                {"correct", f.count(Outcome::kCorrect)},
                {"right_place", f.right_place()},
                {"pose_off", f.count(Outcome::kPoseOff)},
                {"wrong_place", f.count(Outcome::kWrongPlace)},
                {"ambiguous", f.ambiguous()},
                {"ambiguous_with_truth", f.count(Outcome::kAmbiguousWithTruth)},
                {"ambiguous_without_truth", f.count(Outcome::kAmbiguousWithoutTruth)},
                {"unknown", f.count(Outcome::kUnknown)},
                {"best_place_right", f.best_right},
                {"uncertainty_along_covered", f.along_covered},
                {"flat_answers", f.flat},
                {"resolved_by_prior", f.resolved},
                {"resolved_by_prior_right_place", f.resolved_right},
                {"success_rate", f.rate()},
                {"trans_err_m", host::summary_json(f.trans)},
                {"rot_err_deg", host::summary_json(f.rot)},
                {"trans_err_in_median", f.trans.median * kInchesPerMetre},
                {"match_ms_median", f.match_ms.median},
                {"evaluations_median", f.evaluations.median},
                {"sweep_s_median", f.sweep_s.median}};
  if (!fs.faults.empty()) {  // a run without faults reports as it always did
    j.insert("faults", faults_json(fs.faults));
    j.insert("sweep_failed", f.count(Outcome::kSweepFailed));
    j.insert("failsafes", failsafes_json(fs.tally, fs.collisions));
  }
  host::write_json(a.json, j);
  std::cout << "wrote " << a.json << '\n';
}

void write_csv(const std::string& path, const std::vector<Trial>& trials) {
  std::ostringstream f;
  f << "trial,place,true_x_m,true_y_m,true_theta_deg,answer,status,x_m,y_m,theta_deg,"
       "trans_err_in,rot_err_deg,correct,outcome,ambiguity,score,margin,match_ms,evaluations,place_margin,pose_margin,margin_needed,"
       "agreement,known,runner_up,runner_up_score,distinct_best_runner,distinct_runner_best,"
       "deficit_best_runner,closest,deficit_closest,unc_major_in,unc_minor_in,unc_direction_deg,unc_theta_deg,flat,"
       "err_along_in,err_across_in,uncertainty_covers,candidates\n";
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const Trial& t = trials[i];
    f << i + 1 << ',' << t.place << ',' << t.truth.x << ',' << t.truth.y << ','
      << hal::rad_to_deg(t.truth.theta) << ',' << t.answer << ','
      << controller::recognition::to_string(t.status) << ',' << t.estimate.x << ','
      << t.estimate.y << ',' << hal::rad_to_deg(t.estimate.theta) << ','
      << t.trans_err_m * kInchesPerMetre << ',' << t.rot_err_deg << ',' << t.correct << ','
      << host::sim::to_string(t.outcome) << ',' << controller::recognition::to_string(t.result.ambiguity) << ','
      << t.score << ',' << t.margin << ',' << t.match_ms << ',' << t.evaluations << ','
      << t.result.place_margin << ',' << t.result.pose_margin << ',' << t.result.margin_needed << ',' << t.result.agreement << ','
      << t.result.known << ',' << (t.candidates.size() > 1 ? t.candidates[1] : "") << ','
      << (t.result.candidate_count > 1 ? t.result.candidates[1].score : -1) << ','
      << t.distinct_best_runner << ',' << t.distinct_runner_best << ',' << t.deficit_best_runner << ',' << t.closest << ','
      << t.deficit_closest << ',' << t.result.uncertainty.major_m * kInchesPerMetre << ','
      << t.result.uncertainty.minor_m * kInchesPerMetre << ',' << hal::rad_to_deg(t.result.uncertainty.major_direction_rad) << ','
      << hal::rad_to_deg(t.result.uncertainty.theta_rad) << ',' << t.result.uncertainty.flat << ','
      << t.err_along_m * kInchesPerMetre << ',' << t.err_across_m * kInchesPerMetre << ',' << t.uncertainty_covers << ',';
    for (std::size_t k = 0; k < t.candidates.size(); ++k) f << (k ? ";" : "") << t.candidates[k];
    f << '\n';
  }
  host::write_text(path, f.str());
  std::cout << "wrote " << path << '\n';
}

void run_recognize(const RecognizeArgs& a) {
  check_files({{"--world", world_file(a.world)}, {"--db", a.db}},
              {{"--json", a.json}, {"--csv", a.csv}, {"--record", a.record}});
  // Build: the world, the simulator, a controller sized for the world, the host loop.
  const hal::sim::World world = hal::sim::load_world(a.world);
  const hal::RobotConfig robot = hal::io::default_robot_config();
  hal::sim::Simulator simulator(world, robot, hal::sim::default_sim_config(), a.seed);
  simulator.set_people_enabled(a.people == "on");
  controller::core::ControllerOptions options = host::sim::options_for(world);
  options.recognition.matcher = a.matcher == "paper" ? Matcher::kPaper : Matcher::kFast;
  controller::core::Controller ctl(robot, options);
  host::RunLoop loop(simulator, ctl);
  const host::ObserverFactory make_recorder = recorder(a.record, "recognize", a.world, a.seed, a.db);
  const std::unique_ptr<host::TickObserver> rec = make_recorder ? make_recorder(ctl) : nullptr;
  loop.observe(rec.get());

  // Run: the map, then the trials.
  const host::sim::TeachReport taught = host::sim::load_or_teach(a.db, simulator, loop);
  if (taught.loaded) std::cout << "loaded the taught map from " << a.db << '\n';
  FailsafeFigures fs;
  fs.faults = faults_of(world, a.faults);
  simulator.inject_faults(fs.faults);
  const std::uint64_t collisions_before = simulator.stats().collisions;
  std::vector<Trial> trials;
  {
    host::Progress progress("recognizing", static_cast<std::uint64_t>(a.trials));
    host::sim::TrialOptions o;
    o.trials = a.trials;
    o.global = a.mode == "global";
    o.offset_m = a.offset_m;
    o.seed = a.seed;
    o.pose_prior = a.prior == "odometry";
    o.failsafes = &fs.tally;
    trials = host::sim::run_trials(simulator, loop, o,
                                   [&](int done) { progress.update(static_cast<std::uint64_t>(done)); });
  }

  if (rec) {
    rec->finish();
    std::cout << "recorded the run into " << a.record << '\n';
  }

  // Report and write.
  fs.collisions = simulator.stats().collisions - collisions_before;
  const Figures f = figures_of(trials);
  print(a, world, taught, f);
  print_failsafes(f, fs);
  if (!a.json.empty()) write_json(a, world, f, fs);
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
  cmd->add_option("--prior", args->prior,
                  "odometry: before each trial the robot is told a pose near the truth (0.25 m and 3 deg "
                  "of odometry error), and an ambiguous answer among look-alike places resolves to the "
                  "candidate consistent with it; none: no context")
      ->capture_default_str()->check(CLI::IsMember({"none", "odometry"}));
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
  add_record_option(*cmd, args->record);
  add_fault_option(cmd, &args->faults);
  cmd->callback([args] { run_recognize(*args); });
}

}  // namespace magellan::app

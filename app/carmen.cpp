// `magellan carmen map | recognize | localize`: the controller on a real robot's laser log
// (CARMEN format, the Radish data sets; docs/carmen.md). map fuses every scan at its corrected
// pose into one evidence grid and exports it; recognize teaches places along the first
// traversal and tries every later pass; localize teaches the room grid from the first
// traversal and localizes over the whole log from noisy odometry, beside dead reckoning.
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "hal/carmen/carmen_backend.hpp"
#include "host/carmen/localization_run.hpp"
#include "host/carmen/log_map.hpp"
#include "host/carmen/recognition_run.hpp"
#include "host/report.hpp"
#include "storage/map_files.hpp"

namespace magellan::app {

namespace {

using controller::recognition::RecognitionStatus;
using host::fixed;
using host::kInchesPerMetre;
using host::Summary;
namespace hc = host::carmen;

struct CarmenArgs {
  std::string log;
  std::string out;
  double resolution_m = 15.24 / 128.0;
  double place_spacing_m = hc::RecognitionRunOptions{}.place_spacing_m;
  double window_m = hc::RecognitionRunOptions{}.window_m;
  std::string noise = "nomad";
  std::uint64_t seed = 1;
  std::string learn_scale = "on";
  std::string profile = "on";
  std::string json;
  std::string csv;
};

hal::carmen::OdometryNoise noise_of(const std::string& name) {
  const auto n = hal::carmen::odometry_noise_profile(name);
  if (!n) throw std::runtime_error("unknown odometry noise profile '" + name + "'");
  return *n;
}

void print_log(const hal::carmen::CarmenLog& log) {
  const hal::carmen::LaserGeometry& g = log.laser;
  std::cout << "log " << log.source << ": " << log.scans.size() << " scans of " << g.beams << " beams ("
            << g.rays << " carried, " << fixed(hal::rad_to_deg(g.step_rad * g.stride), 2) << " deg apart, no return at "
            << fixed(g.max_range_m, 2) << " m), " << log.odometry.size() << " ODOM lines, "
            << (hal::carmen::timestamps_usable(log) ? "played at the logged times" : "timestamps unusable: paced by motion")
            << (log.truncated ? "; the log ends mid-line: its last line was not read" : "") << "\n";
}

struct Progress {
  std::unique_ptr<host::Progress> bar;
  void operator()(int done, int total) {
    if (!bar) bar = std::make_unique<host::Progress>("carmen", static_cast<std::uint64_t>(total));
    bar->update(static_cast<std::uint64_t>(done));
  }
};

void run_map(const CarmenArgs& a) {
  check_files({{"--log", a.log}}, {{"--out", a.out}, {"--out (its image)", storage::export_image_path(a.out)}});
  const hal::carmen::CarmenLog log = hal::carmen::read_log(a.log);
  print_log(log);
  const hc::LogMap m = hc::build_map(log, a.resolution_m);
  const std::string image = storage::export_map_files(m.grid, a.out, "magellan carmen map: " + log.source);
  host::Table t({"figure", "value"});
  t.row({"scans fused", std::to_string(m.scans)});
  t.row({"grid", std::to_string(m.grid.width) + " x " + std::to_string(m.grid.height) + " cells of " +
                     fixed(m.grid.resolution_m, 4) + " m (" + fixed(m.grid.width * m.grid.resolution_m, 1) +
                     " x " + fixed(m.grid.height * m.grid.resolution_m, 1) + " m)"});
  t.row({"centre in the log frame", fixed(m.grid.origin.x, 3) + ", " + fixed(m.grid.origin.y, 3) + " m"});
  t.row({"occupied / free / unknown cells",
         std::to_string(m.occupied) + " / " + std::to_string(m.free) + " / " + std::to_string(m.unknown)});
  std::cout << '\n' << t.render() << "wrote " << a.out << " and " << image << '\n';
}

// The figures of a set of trials.
struct Figures {
  int n = 0, correct = 0, right_place = 0, off = 0, unknown = 0, ambiguous = 0, wrong_place = 0;
  Summary trans, rot, match_ms, evaluations;
};

Figures figures_of(const std::vector<hc::CarmenTrial>& trials) {
  Figures f;
  std::vector<double> te, re, ms, ev;
  for (const hc::CarmenTrial& t : trials) {
    const bool recognized = t.status == RecognitionStatus::kRecognized;
    f.correct += t.correct;
    f.right_place += recognized && t.right_place;
    f.off += recognized && t.right_place && !t.correct;
    f.unknown += t.status == RecognitionStatus::kUnknown;
    f.ambiguous += t.status == RecognitionStatus::kAmbiguous;
    f.wrong_place += recognized && !t.right_place;
    if (recognized && t.right_place) te.push_back(t.trans_err_m), re.push_back(t.rot_err_deg);
    ms.push_back(t.match_ms);
    ev.push_back(t.evaluations);
  }
  f.n = static_cast<int>(trials.size());
  f.trans = host::summarize(te);
  f.rot = host::summarize(re);
  f.match_ms = host::summarize(ms);
  f.evaluations = host::summarize(ev);
  return f;
}

void print_recognition(const CarmenArgs& a, const hc::RecognitionRun& r, const Figures& f) {
  std::cout << "magellan carmen recognize: place spacing " << fixed(a.place_spacing_m, 2) << " m, window "
            << fixed(a.window_m, 2) << " m, corridor profile " << a.profile << ", odometry noise " << a.noise
            << ", seed " << a.seed << "\n"
            << r.places.size() << " places taught along the first traversal, " << f.n
            << " trials (later passes within 0.5 m of a place, any heading)\n\n";
  host::Table t({"figure", "median", "p95", "max"});
  auto row = [&t](const std::string& name, const Summary& s, double scale, int decimals) {
    t.row({name, fixed(s.median * scale, decimals), fixed(s.p95 * scale, decimals), fixed(s.max * scale, decimals)});
  };
  row("translation error (right place), in", f.trans, kInchesPerMetre, 1);
  row("heading error (right place), deg", f.rot, 1.0, 2);
  row("matching time, ms", f.match_ms, 1.0, 1);
  row("evaluations", f.evaluations, 1.0, 0);
  std::cout << t.render() << '\n';
  host::Table c({"answer", "trials"});
  c.row({"correct (right place, within 6 in and 3 deg)", std::to_string(f.correct)});
  c.row({"right place, pose beyond 6 in or 3 deg", std::to_string(f.off)});
  c.row({"ambiguous", std::to_string(f.ambiguous)});
  c.row({"unknown", std::to_string(f.unknown)});
  c.row({"wrong place", std::to_string(f.wrong_place)});
  std::cout << c.render();
}

void write_recognition_json(const CarmenArgs& a, const hc::RecognitionRun& r, const Figures& f) {
  toml::table j{{"log", a.log},
                {"mode", "global"},
                {"matcher", "fast"},
                {"place_spacing_m", a.place_spacing_m},
                {"window_m", a.window_m},
                {"corridor_profile", a.profile},
                {"odometry_noise", a.noise},
                {"seed", static_cast<std::int64_t>(a.seed)},
                {"places", static_cast<std::int64_t>(r.places.size())},
                {"trials", f.n},
                {"correct", f.correct},
                {"right_place", f.right_place},
                {"right_place_off", f.off},
                {"unknown", f.unknown},
                {"ambiguous", f.ambiguous},
                {"wrong_place", f.wrong_place},
                {"success_rate", f.n ? static_cast<double>(f.correct) / f.n : 0.0},
                {"trans_err_m", host::summary_json(f.trans)},
                {"rot_err_deg", host::summary_json(f.rot)},
                {"trans_err_in_median", f.trans.median * kInchesPerMetre},
                {"match_ms_median", f.match_ms.median},
                {"evaluations_median", f.evaluations.median}};
  host::write_json(a.json, j);
  std::cout << "wrote " << a.json << '\n';
}

void write_recognition_csv(const std::string& path, const hc::RecognitionRun& r) {
  std::ostringstream f;
  f << "trial,place,scan,offset_m,heading_change_deg,true_x_m,true_y_m,true_theta_deg,answer,status,"
       "x_m,y_m,theta_deg,trans_err_in,rot_err_deg,correct,score,margin,agreement,deficit_x,deficit_y,match_ms,"
       "evaluations\n";
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    const hc::CarmenTrial& t = r.trials[i];
    f << i + 1 << ",p" << t.place + 1 << ',' << t.window.scan << ',' << t.offset_m << ',' << t.heading_change_deg
      << ',' << t.truth.x << ',' << t.truth.y << ',' << hal::rad_to_deg(t.truth.theta) << ',' << t.answer << ','
      << controller::recognition::to_string(t.status) << ',' << t.estimate.x << ',' << t.estimate.y << ','
      << hal::rad_to_deg(t.estimate.theta) << ',' << t.trans_err_m * kInchesPerMetre << ',' << t.rot_err_deg
      << ',' << t.correct << ',' << t.score << ',' << t.margin << ',' << t.agreement << ',' << t.deficit_x << ',' << t.deficit_y << ',' << t.match_ms << ',' << t.evaluations << '\n';
  }
  host::write_text(path, f.str());
  std::cout << "wrote " << path << '\n';
}

void run_recognize(const CarmenArgs& a) {
  check_files({{"--log", a.log}}, {{"--json", a.json}, {"--csv", a.csv}});
  const hal::carmen::CarmenLog log = hal::carmen::read_log(a.log);
  print_log(log);
  hc::RecognitionRunOptions o;
  o.place_spacing_m = a.place_spacing_m;
  o.window_m = a.window_m;
  o.corridor_profile = a.profile == "on";
  o.noise = noise_of(a.noise);
  o.seed = a.seed;
  Progress progress;
  const hc::RecognitionRun r = hc::run_recognition(log, o, std::ref(progress));
  progress.bar.reset();
  const Figures f = figures_of(r.trials);
  print_recognition(a, r, f);
  if (!a.json.empty()) write_recognition_json(a, r, f);
  if (!a.csv.empty()) write_recognition_csv(a.csv, r);
}

// Translation and heading error statistics over the scans (all of them, or the revisits).
struct Errors {
  Summary trans, heading;
  int n = 0;
};

Errors errors_of(const hc::CarmenLocalization& r, bool revisits_only) {
  std::vector<double> t, h;
  for (const hc::ScanSample& s : r.samples)
    if (!revisits_only || s.revisit) t.push_back(s.trans_err_m), h.push_back(std::abs(s.heading_err_deg));
  return {host::summarize(t), host::summarize(h), static_cast<int>(t.size())};
}

void print_localization(const CarmenArgs& a, const hc::CarmenLocalization& cl, const hc::CarmenLocalization& dr) {
  const Errors c = errors_of(cl, false), d = errors_of(dr, false);
  const Errors cr = errors_of(cl, true), drr = errors_of(dr, true);
  std::cout << "magellan carmen localize: odometry noise " << a.noise << ", seed " << a.seed << ", learn scale "
            << a.learn_scale << ", " << fixed(cl.distance_m, 1) << " m, " << c.n << " scans (" << cr.n
            << " over ground taught from other scans)\nroom grid " << cl.room_width << " x " << cl.room_height
            << " cells taught from " << cl.taught_scans << " scans of the first traversal\n\n";
  host::Table t({"figure", "continuous localization", "dead reckoning"});
  const double in = kInchesPerMetre;
  auto both = [&](const std::string& name, double x, double y, int dec) { t.row({name, fixed(x, dec), fixed(y, dec)}); };
  both("translation error mean, in", c.trans.mean * in, d.trans.mean * in, 1);
  both("translation error p95, in", c.trans.p95 * in, d.trans.p95 * in, 1);
  both("translation error max, in", c.trans.max * in, d.trans.max * in, 1);
  both("translation error at the end, in", cl.end_error_m() * in, dr.end_error_m() * in, 1);
  both("heading error mean, deg", c.heading.mean, d.heading.mean, 2);
  both("heading error max, deg", c.heading.max, d.heading.max, 2);
  both("revisits: translation error mean, in", cr.trans.mean * in, drr.trans.mean * in, 1);
  both("revisits: translation error max, in", cr.trans.max * in, drr.trans.max * in, 1);
  t.row({"registrations accepted / rejected", std::to_string(cl.accepted) + " / " + std::to_string(cl.rejected), "-"});
  t.row({"... of the accepted, partial (one axis)", std::to_string(cl.partial), "-"});
  t.row({"recovery searches (accepted)", std::to_string(cl.recoveries) + " (" + std::to_string(cl.recovered) + ")", "-"});
  t.row({"mean correction, in", fixed(cl.correction_mean_m * in, 2), "-"});
  t.row({"translation scale learned", fixed(cl.translation_scale, 4), "-"});
  std::cout << t.render();
}

toml::table run_json(const hc::CarmenLocalization& r, const Errors& e, const Errors& revisits) {
  auto count = [](std::uint64_t n) { return static_cast<std::int64_t>(n); };
  return toml::table{{"trans_err_m", toml::table{{"mean", e.trans.mean}, {"p95", e.trans.p95},
                                                 {"max", e.trans.max}, {"end", r.end_error_m()}}},
                     {"trans_err_in_mean", e.trans.mean * kInchesPerMetre},
                     {"trans_err_in_max", e.trans.max * kInchesPerMetre},
                     {"heading_err_deg", toml::table{{"mean", e.heading.mean}, {"max", e.heading.max}}},
                     {"revisits", toml::table{{"scans", revisits.n},
                                              {"trans_err_in_mean", revisits.trans.mean * kInchesPerMetre},
                                              {"trans_err_in_max", revisits.trans.max * kInchesPerMetre},
                                              {"heading_err_deg_mean", revisits.heading.mean}}},
                     {"registrations_accepted", count(r.accepted)},
                     {"registrations_rejected", count(r.rejected)},
                     {"recovery_searches", count(r.recoveries)},
                     {"recovery_searches_accepted", count(r.recovered)},
                     {"registrations_partial", count(r.partial)},
                     {"translation_scale", r.translation_scale},
                     {"correction_mean_m", r.correction_mean_m},
                     {"distance_m", r.distance_m}};
}

void write_localization_csv(const std::string& path, const hc::CarmenLocalization& cl, const hc::CarmenLocalization& dr) {
  std::ostringstream f;
  f << "mode,scan,distance_m,trans_err_in,heading_err_deg,revisit,translation_scale\n";  // heading: estimate - truth
  for (const auto* r : {&cl, &dr})
    for (const hc::ScanSample& s : r->samples)
      f << (r == &cl ? "cl" : "dead_reckoning") << ',' << s.scan << ',' << s.distance_m << ','
        << s.trans_err_m * kInchesPerMetre << ',' << s.heading_err_deg << ',' << s.revisit << ',' << s.scale << '\n';
  host::write_text(path, f.str());
  std::cout << "wrote " << path << '\n';
}

void run_localize(const CarmenArgs& a) {
  check_files({{"--log", a.log}}, {{"--json", a.json}, {"--csv", a.csv}});
  const hal::carmen::CarmenLog log = hal::carmen::read_log(a.log);
  print_log(log);
  hc::LocalizationRunOptions o;
  o.noise = noise_of(a.noise);
  o.seed = a.seed;
  o.learn_scale = a.learn_scale == "on";
  Progress p1, p2;
  const hc::CarmenLocalization cl = hc::run_localization(log, o, std::ref(p1));
  p1.bar.reset();
  o.localize = false;
  const hc::CarmenLocalization dr = hc::run_localization(log, o, std::ref(p2));
  p2.bar.reset();
  print_localization(a, cl, dr);
  if (!a.csv.empty()) write_localization_csv(a.csv, cl, dr);
  if (a.json.empty()) return;
  toml::table j{{"log", a.log},
                {"odometry_noise", a.noise},
                {"learn_scale", a.learn_scale},
                {"seed", static_cast<std::int64_t>(a.seed)},
                {"distance_m", cl.distance_m},
                {"scans", static_cast<std::int64_t>(cl.samples.size())},
                {"cl", run_json(cl, errors_of(cl, false), errors_of(cl, true))},
                {"dead_reckoning", run_json(dr, errors_of(dr, false), errors_of(dr, true))}};
  host::write_json(a.json, j);
  std::cout << "wrote " << a.json << '\n';
}

void add_log_option(CLI::App* cmd, CarmenArgs& a) {
  cmd->add_option("--log", a.log, "CARMEN log (FLASER / ROBOTLASER1 lines), gzip or plain")->required();
}

void add_noise_options(CLI::App* cmd, CarmenArgs& a) {
  cmd->add_option("--odometry-noise", a.noise,
                  "Odometry error profile (docs/carmen.md): none, nomad (the simulator's Nomad 200), rough (twice nomad)")
      ->capture_default_str()->check(CLI::IsMember(hal::carmen::odometry_noise_profiles()));
  cmd->add_option("--seed", a.seed, "Seed of the odometry noise")->capture_default_str()->check(seed_number());
}

}  // namespace

void add_carmen_command(CLI::App& app) {
  auto a = std::make_shared<CarmenArgs>();
  CLI::App* carmen = app.add_subcommand(
      "carmen", "The controller on a real robot's laser log (CARMEN format: the Radish data sets)");
  carmen->require_subcommand(1);
  CLI::App* map = carmen->add_subcommand(
      "map", "Fuse every scan at its corrected pose into one evidence grid; export it as map_server PGM + YAML");
  add_log_option(map, *a);
  map->add_option("--out", a->out, "YAML file to write (the PGM goes beside it)")->required();
  map->add_option("--resolution", a->resolution_m, "Cell size, m")->capture_default_str()->check(finite_in(0.01, 2.0));
  map->callback([a] { run_map(*a); });

  CLI::App* rec = carmen->add_subcommand(
      "recognize",
      "Teach places along the first traversal, then recognize (over 360 deg, no prior) at every later\n"
      "pass within 0.5 m of a place; correct: right place, within 6 in and 3 deg of the corrected pose");
  add_log_option(rec, *a);
  rec->add_option("--place-spacing", a->place_spacing_m, "A place every this many metres of new ground")
      ->capture_default_str()->check(finite_in(0.7, 100.0));
  rec->add_option("--window", a->window_m, "Each grid from the scans within half this travel either side, m")
      ->capture_default_str()->check(finite_in(0.0, 50.0));
  rec->add_option("--corridor-profile", a->profile,
                  "An answer whose position slides along a corridor is ambiguous (docs/carmen.md)")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  add_noise_options(rec, *a);
  rec->add_option("--json", a->json, "Also write the figures as JSON to this file");
  rec->add_option("--csv", a->csv, "Also write one row per trial as CSV to this file");
  rec->callback([a] { run_recognize(*a); });

  CLI::App* loc = carmen->add_subcommand(
      "localize",
      "Teach the room grid from the first traversal, then localize over the whole log from noisy\n"
      "odometry, twice from one seed: with continuous localization and with dead reckoning alone");
  add_log_option(loc, *a);
  add_noise_options(loc, *a);
  loc->add_option("--learn-scale", a->learn_scale, "Learn the encoders' translation scale from the corrections")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  loc->add_option("--json", a->json, "Also write the figures as JSON to this file");
  loc->add_option("--csv", a->csv, "Write the error at every scan as CSV to this file");
  loc->callback([a] { run_localize(*a); });
}

}  // namespace magellan::app

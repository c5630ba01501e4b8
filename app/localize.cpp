// `magellan localize`: teaches the world (or loads its map from --db), starts the robot at a
// known pose and drives random legs through the rooms for a given distance, twice from the
// same seed -- with continuous localization (paper 2.4) and with dead reckoning alone -- and
// reports the pose error against the simulated truth (host/sim/localization_run.hpp).
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "app/record_option.hpp"
#include "app/fault_options.hpp"
#include "host/report.hpp"
#include "host/sim/localization_run.hpp"

namespace magellan::app {

namespace {

using host::fixed;
using host::kInchesPerMetre;
using host::Summary;
using host::sim::LocalizationRun;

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
  std::string record;
  std::vector<std::string> faults;
};

// Translation and heading error statistics of one run.
struct Errors {
  Summary trans, heading;
};

Errors errors_of(const LocalizationRun& r) {
  std::vector<double> t, h;
  for (const host::sim::Sample& s : r.samples) t.push_back(s.trans_err_m), h.push_back(std::abs(s.heading_err_deg));
  return {host::summarize(t), host::summarize(h)};
}

void print_failsafes(const std::vector<hal::sim::Fault>& faults, const LocalizationRun& cl,
                     const LocalizationRun& dr) {
  std::cout << "\nfaults injected: " << fault_list(faults) << '\n';
  std::cout << "failsafes, continuous localization: " << cl.failsafes.summary() << "; collisions "
            << cl.collisions << '\n';
  std::cout << "failsafes, dead reckoning: " << dr.failsafes.summary() << "; collisions " << dr.collisions
            << '\n';
}

void print(const LocalizeArgs& a, const hal::sim::World& world, const LocalizationRun& cl,
           const LocalizationRun& dr, const Errors& ce, const Errors& de) {
  std::cout << (cl.loaded ? "map loaded from " + a.db : std::string("map taught in memory")) << '\n';
  std::cout << "magellan localize: world " << world.name << ", layout "
            << (a.layout.empty() ? "as taught" : a.layout) << ", adapt " << a.adapt << ", seed "
            << a.seed << ", learn scale " << a.learn_scale << ", people on, " << fixed(cl.distance_m, 1)
            << " m driven\n\n";
  host::Table t({"figure", "continuous localization", "dead reckoning"});
  auto both = [&](const std::string& name, double c, double d, int dec) {
    t.row({name, fixed(c, dec), fixed(d, dec)});
  };
  auto counts = [&](const std::string& name, std::uint64_t c1, std::uint64_t c2, std::uint64_t d1,
                    std::uint64_t d2) {
    t.row({name, std::to_string(c1) + " / " + std::to_string(c2), std::to_string(d1) + " / " + std::to_string(d2)});
  };
  const double in = kInchesPerMetre;
  both("translation error mean, m", ce.trans.mean, de.trans.mean, 3);
  both("translation error p95, m", ce.trans.p95, de.trans.p95, 3);
  both("translation error max, m", ce.trans.max, de.trans.max, 3);
  both("translation error mean, in", ce.trans.mean * in, de.trans.mean * in, 1);
  both("translation error p95, in", ce.trans.p95 * in, de.trans.p95 * in, 1);
  both("translation error max, in", ce.trans.max * in, de.trans.max * in, 1);
  both("translation error at the end, in", cl.end_error_m() * in, dr.end_error_m() * in, 1);
  both("heading error mean, deg", ce.heading.mean, de.heading.mean, 2);
  both("heading error max, deg", ce.heading.max, de.heading.max, 2);
  counts("registrations accepted / rejected", cl.accepted, cl.rejected, dr.accepted, dr.rejected);
  t.row({"... of the accepted, partial (one axis)", std::to_string(cl.partial), "-"});
  t.row({"recovery searches (accepted)",
         std::to_string(cl.recoveries) + " (" + std::to_string(cl.recovered) + ")", "-"});
  t.row({"mean correction, in", fixed(cl.correction_mean_m * in, 2), "-"});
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
}

void write_errors_csv(const std::string& path, const LocalizationRun& cl, const LocalizationRun& dr) {
  std::ostringstream f;
  f << "mode,distance_m,trans_err_m,trans_err_in,heading_err_deg,room,translation_scale\n";  // heading: estimate - truth
  auto rows = [&](const char* mode, const LocalizationRun& r) {
    double next = 0.0;
    for (const host::sim::Sample& s : r.samples) {
      if (s.distance_m < next) continue;
      next = s.distance_m + 0.5;
      f << mode << ',' << s.distance_m << ',' << s.trans_err_m << ',' << s.trans_err_m * kInchesPerMetre
        << ',' << s.heading_err_deg << ',' << r.rooms[static_cast<std::size_t>(s.room)] << ',' << s.scale
        << '\n';
    }
  };
  rows("cl", cl);
  rows("dead_reckoning", dr);
  host::write_text(path, f.str());
  std::cout << "wrote " << path << '\n';
}

void write_registrations_csv(const std::string& path, const LocalizationRun& cl) {
  std::ostringstream f;
  f << "distance_m,status,recovery,score,margin,agreement,occupied_fraction,deficit_x,deficit_y,"
       "turned_lead,correction_in,error_before_in\n";
  for (const host::sim::RegistrationRow& r : cl.registrations)
    f << r.distance_m << ',' << r.status << ',' << (r.recovery ? 1 : 0) << ',' << r.score << ','
      << r.margin << ',' << r.agreement << ',' << r.occupied_fraction << ',' << r.deficit_x << ','
      << r.deficit_y << ',' << r.turned_lead << ',' << r.correction_m * kInchesPerMetre << ','
      << r.error_m * kInchesPerMetre << '\n';
  host::write_text(path, f.str());
  std::cout << "wrote " << path << '\n';
}

toml::table run_json(const LocalizationRun& r, const Errors& e) {
  const Summary& te = e.trans;
  auto count = [](std::uint64_t n) { return static_cast<std::int64_t>(n); };
  return toml::table{{"trans_err_m", toml::table{{"mean", te.mean}, {"p95", te.p95}, {"max", te.max},
                                                 {"end", r.end_error_m()}}},
                     {"trans_err_in_mean", te.mean * kInchesPerMetre},
                     {"heading_err_deg", toml::table{{"mean", e.heading.mean}, {"max", e.heading.max}}},
                     {"registrations_accepted", count(r.accepted)},
                     {"registrations_rejected", count(r.rejected)},
                     {"recovery_searches", count(r.recoveries)},
                     {"recovery_searches_accepted", count(r.recovered)},
                     {"registrations_partial", count(r.partial)},
                     {"adapted_cells", count(r.adapted_cells)},
                     {"adapted_state_changes", count(r.adapted_state_changes)},
                     {"translation_scale", r.translation_scale},
                     {"correction_mean_m", r.correction_mean_m},
                     {"distance_m", r.distance_m},
                     {"goals_failed", count(r.goals_failed)}};
}

void write_json(const LocalizeArgs& a, const hal::sim::World& world, const LocalizationRun& cl,
                const LocalizationRun& dr, const Errors& ce, const Errors& de,
                const std::vector<hal::sim::Fault>& faults) {
  toml::table j{{"world", world.name},
                {"layout", a.layout.empty() ? std::string("taught") : a.layout},
                {"adapt", a.adapt},
                {"learn_scale", a.learn_scale},
                {"seed", static_cast<std::int64_t>(a.seed)},
                {"distance_m", a.distance_m},
                {"cl", run_json(cl, ce)},
                {"dead_reckoning", run_json(dr, de)}};
  if (!faults.empty()) {  // a run without faults reports as it always did
    j.insert("faults", faults_json(faults));
    j["cl"].as_table()->insert("failsafes", failsafes_json(cl.failsafes, cl.collisions));
    j["dead_reckoning"].as_table()->insert("failsafes", failsafes_json(dr.failsafes, dr.collisions));
  }
  host::write_json(a.json, j);
  std::cout << "wrote " << a.json << '\n';
}

void run_localize(const LocalizeArgs& a) {
  check_files({{"--world", world_file(a.world)}, {"--db", a.db}},
              {{"--json", a.json}, {"--csv", a.csv}, {"--registrations", a.registrations}, {"--record", a.record}});
  if (a.adapt == "on") check_adaptable_map(a.db);  // fail now, not after the whole drive
  const hal::sim::World world = hal::sim::load_world(a.world);
  if (!a.layout.empty() && !world.find_layout(a.layout))
    throw std::runtime_error(world.source + ": no layout '" + a.layout + "'");
  host::sim::LocalizationRunOptions o{a.db, a.layout, true, a.adapt == "on", a.learn_scale == "on",
                                      a.distance_m, a.seed, {}, {}};
  o.faults = faults_of(world, a.faults);
  o.observe = recorder(a.record, "localize", a.world, a.seed, a.db);  // the first run only
  const LocalizationRun cl = host::sim::run_localization(world, o);
  if (!a.record.empty()) std::cout << "recorded the continuous-localization run into " << a.record << '\n';
  o.observe = nullptr;
  o.localize = false;
  const LocalizationRun dr = host::sim::run_localization(world, o);
  const Errors ce = errors_of(cl), de = errors_of(dr);
  print(a, world, cl, dr, ce, de);
  print_failsafes(o.faults, cl, dr);
  if (!a.csv.empty()) write_errors_csv(a.csv, cl, dr);
  if (!a.registrations.empty()) write_registrations_csv(a.registrations, cl);
  if (!a.json.empty()) write_json(a, world, cl, dr, ce, de, o.faults);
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
      ->capture_default_str()->check(finite_in(1.0, 1e6));
  cmd->add_option("--layout", args->layout, "Furniture layout applied after teaching (e.g. rearranged)");
  cmd->add_option("--adapt", args->adapt, "Map adaptation: fuse accepted short-term grids into the room grid")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--learn-scale", args->learn_scale,
                  "Learn the encoders' translation scale from the corrections")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--seed", args->seed, "Seed of the simulator and of the route")
      ->capture_default_str()->check(seed_number());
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
  add_record_option(*cmd, args->record);
  add_fault_option(cmd, &args->faults);
  cmd->callback([args] { run_localize(*args); });
}

}  // namespace magellan::app

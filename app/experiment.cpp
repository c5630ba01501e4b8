// `magellan experiment`: the paper's navigation experiments (section 3) on a simulated world:
// teach or load the map, run the world's tasks with people walking, and report each task and
// the summary beside the paper's figures (host/sim/experiment.hpp). --block closes a door
// after teaching (--reopen-after opens it again), --kidnap-at carries the robot to another
// room mid-task.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "app/fault_options.hpp"
#include "app/record_option.hpp"
#include "host/report.hpp"
#include "host/sim/experiment.hpp"

namespace magellan::app {

namespace {

using host::fixed;
using host::sim::ExperimentResult;
using host::sim::TaskRecord;

struct ExperimentArgs {
  host::sim::ExperimentOptions o;
  std::string tasks = "all";
  std::string people = "on";
  std::string json;
  std::string csv;
  std::string events;
  std::string record;
  std::vector<std::string> faults;
};

double median_of(const ExperimentResult& r, double TaskRecord::*field) {
  std::vector<double> v;
  for (const TaskRecord& t : r.tasks)
    if (t.*field >= 0) v.push_back(t.*field);
  return host::summarize(v).median;
}

template <typename F>
int count_if(const ExperimentResult& r, F pred) {
  int n = 0;
  for (const TaskRecord& k : r.tasks) n += pred(k) ? 1 : 0;
  return n;
}
int count_of(const ExperimentResult& r, bool TaskRecord::*field) {
  return count_if(r, [&](const TaskRecord& k) { return k.*field; });
}

int identified_starts(const ExperimentResult& r) {
  return count_if(r, [](const TaskRecord& k) { return k.start_identified(); });
}

int false_arrivals(const ExperimentResult& r) {
  return count_if(r, [](const TaskRecord& k) { return k.outcome == host::sim::kFalseArrival; });
}

std::string num(double v, int d) { return v < 0 ? "-" : fixed(v, d); }

void print_tasks(const ExperimentResult& r) {
  host::Table t({"#", "from", "to", "start", "start err in/deg", "outcome", "arrival err in/deg", "offset in",
                 "links", "fail", "plans", "path m", "ratio", "sim s", "contacts", "kept waiting s"});
  for (const TaskRecord& k : r.tasks)
    t.row({std::to_string(k.index + 1), k.from, k.to,
           k.start_recognized ? "yes" : k.start_identified() ? "by " + k.start_identified_by : "no",
           num(k.start_err_in, 1) + " / " + num(k.start_err_deg, 1), k.outcome,
           num(k.arrival_err_in, 1) + " / " + num(k.arrival_err_deg, 1), num(k.arrival_offset_in, 1),
           std::to_string(k.links), std::to_string(k.failures), std::to_string(k.replans), fixed(k.path_m, 1),
           num(k.path_ratio, 2), fixed(k.sim_s, 0), std::to_string(k.collisions),
           fixed(k.people_waited_s, 0)});
  std::cout << t.render();
}

void print_summary(const ExperimentArgs& a, const ExperimentResult& r) {
  const int started = count_of(r, &TaskRecord::start_recognized), identified = identified_starts(r);
  int kidnapped = 0, noticed = 0, recovered = 0;
  for (const TaskRecord& k : r.tasks) {
    if (k.kidnapped_at_s >= 0) {
      ++kidnapped;
      noticed += k.noticed_after_s >= 0 && k.noticed_after_s <= 30.0 ? 1 : 0;
      recovered += k.succeeded ? 1 : 0;
    }
  }
  const int n = static_cast<int>(r.tasks.size());
  host::Table t({"figure", "this run", "paper (section 3)"});
  t.row({"tasks succeeded", std::to_string(r.succeeded()) + " / " + std::to_string(n), "15 / 15 in each lab"});
  t.row({"start place recognized by the first answer", std::to_string(started) + " / " + std::to_string(n), "every time"});
  t.row({"start place told, at once or by a short move or the first arrival (look-alikes)",
         std::to_string(identified) + " / " + std::to_string(n), "-"});
  t.row({"recognition error at the start, median in / deg",
         fixed(median_of(r, &TaskRecord::start_err_in), 1) + " / " + fixed(median_of(r, &TaskRecord::start_err_deg), 1),
         "3 in / 2 deg"});
  t.row({"pose error at arrival, median in / deg",
         fixed(median_of(r, &TaskRecord::arrival_err_in), 1) + " / " + fixed(median_of(r, &TaskRecord::arrival_err_deg), 1),
         "6 in / 1 deg, 10 in / 4 deg (localization)"});
  t.row({"distance from the goal place's centre, median in", fixed(median_of(r, &TaskRecord::arrival_offset_in), 1), "-"});
  t.row({"path / shortest collision-free route, median", fixed(median_of(r, &TaskRecord::path_ratio), 2), "-"});
  t.row({"contacts with walls, furniture or people", std::to_string(r.collisions()), "none reported"});
  t.row({"false arrivals (said arrived, truly away from the goal)", std::to_string(false_arrivals(r)), "-"});
  t.row({"people kept waiting by the robot in their way, person-s (turned back)",
         fixed(r.people_waited_s(), 0) + " (" + std::to_string(r.people_turned_back()) + ")", "-"});
  if (!r.blocked_links.empty())
    t.row({"failed attempts on the blocked link before re-routing", std::to_string(r.attempts_before_reroute), "-"});
  if (kidnapped > 0) {
    t.row({"kidnaps noticed within 30 s", std::to_string(noticed) + " / " + std::to_string(kidnapped), "-"});
    t.row({"kidnapped tasks completed", std::to_string(recovered) + " / " + std::to_string(kidnapped), "-"});
  }
  t.row({"wall time of the tasks, s", fixed(r.wall_s, 1), "-"});
  std::cout << '\n' << t.render();
  (void)a;
}

toml::table task_json(const TaskRecord& k) {
  toml::array visited;
  for (const std::string& v : k.visited) visited.push_back(v);
  return toml::table{{"from", k.from}, {"to", k.to}, {"outcome", k.outcome}, {"succeeded", k.succeeded},
                     {"start_recognized", k.start_recognized}, {"start_identified", k.start_identified()},
                     {"start_identified_by", k.start_identified_by}, {"start_err_in", k.start_err_in},
                     {"start_err_deg", k.start_err_deg}, {"arrival_err_in", k.arrival_err_in},
                     {"arrival_err_deg", k.arrival_err_deg}, {"arrival_offset_in", k.arrival_offset_in},
                     {"links", k.links}, {"failures", k.failures}, {"replans", k.replans}, {"path_m", k.path_m},
                     {"shortest_m", k.shortest_m}, {"path_ratio", k.path_ratio}, {"sim_s", k.sim_s},
                     {"collisions", k.collisions}, {"people_waited_s", k.people_waited_s},
                     {"people_turned_back", k.people_turned_back}, {"kidnapped_at_s", k.kidnapped_at_s},
                     {"noticed_after_s", k.noticed_after_s}, {"visited", visited}};
}

void write_json(const ExperimentArgs& a, const ExperimentResult& r) {
  toml::array per_task;
  for (const TaskRecord& k : r.tasks) per_task.push_back(task_json(k));
  toml::array changes;
  for (const auto& c : r.changes)
    changes.push_back(toml::table{{"task", c.task}, {"from", c.from}, {"to", c.to}, {"reason", c.reason},
                                  {"before", c.before}, {"after", c.after}});
  toml::table j{{"world", r.world}, {"seed", static_cast<std::int64_t>(a.o.seed)},
                {"tasks", static_cast<std::int64_t>(r.tasks.size())}, {"succeeded", r.succeeded()},
                {"collisions", r.collisions()}, {"false_arrivals", false_arrivals(r)},
                {"people_waited_s", r.people_waited_s()}, {"people_turned_back", r.people_turned_back()},
                {"start_recognized", count_of(r, &TaskRecord::start_recognized)},
                {"start_identified", identified_starts(r)},
                {"recognition_err_in_median", median_of(r, &TaskRecord::start_err_in)},
                {"arrival_err_in_median", median_of(r, &TaskRecord::arrival_err_in)},
                {"path_ratio_median", median_of(r, &TaskRecord::path_ratio)}, {"per_task", per_task},
                {"link_changes", changes}};
  if (!r.faults.empty()) j.insert("faults", faults_json(r.faults));
  if (!a.o.block.empty()) {
    toml::array links;
    for (const std::string& l : r.blocked_links) links.push_back(l);
    j.insert("blocked_link", links);
    j.insert("attempts_before_reroute", r.attempts_before_reroute);
  }
  host::write_json(a.json, j);
  std::cout << "wrote " << a.json << '\n';
}

void write_csv(const std::string& path, const ExperimentResult& r) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "task,from,to,outcome,start_recognized,start_err_in,start_err_deg,arrival_err_in,arrival_err_deg,"
       "arrival_offset_in,links,failures,replans,path_m,shortest_m,path_ratio,sim_s,collisions,kidnapped_at_s,"
       "noticed_after_s,start_identified_by,people_waited_s,people_turned_back\n";
  for (const TaskRecord& k : r.tasks)
    f << k.index + 1 << ',' << k.from << ',' << k.to << ',' << k.outcome << ',' << (k.start_recognized ? 1 : 0) << ','
      << k.start_err_in << ',' << k.start_err_deg << ',' << k.arrival_err_in << ',' << k.arrival_err_deg << ','
      << k.arrival_offset_in << ',' << k.links << ',' << k.failures << ',' << k.replans << ',' << k.path_m << ','
      << k.shortest_m << ',' << k.path_ratio << ',' << k.sim_s << ',' << k.collisions << ',' << k.kidnapped_at_s
      << ',' << k.noticed_after_s << ',' << k.start_identified_by << ',' << k.people_waited_s << ','
      << k.people_turned_back << '\n';
  std::cout << "wrote " << path << '\n';
}

void run(ExperimentArgs& a) {
  check_files({{"--world", world_file(a.o.world)}},
              {{"--db", a.o.db, true}, {"--json", a.json}, {"--csv", a.csv}, {"--events", a.events},
               {"--record", a.record}});
  a.o.people = a.people != "off";
  a.o.task_limit = a.tasks == "all" ? 0 : std::stoi(a.tasks);
  if (a.o.task_limit < 0 || a.o.repeat < 1) throw std::runtime_error("--tasks and --repeat must be positive");
  a.o.faults = parse_faults(a.faults);
  a.o.observe = recorder(a.record, "experiment", a.o.world, a.o.seed, a.o.db);
  std::ostringstream events;
  const ExperimentResult r = host::sim::run_experiment(
      a.o, a.events.empty() ? host::sim::ExperimentSink{}
                            : [&events](int task, const controller::core::Event&, const std::string& text) {
                                if (!text.empty()) events << "task " << task + 1 << ' ' << text << '\n';
                              });
  if (!a.events.empty()) {
    host::write_text(a.events, events.str());
    std::cout << "wrote the events into " << a.events << '\n';
  }
  std::cout << (r.loaded ? "map loaded from " + a.o.db
                         : a.o.db.empty() ? std::string("map taught in memory") : "map taught into " + a.o.db)
            << '\n';
  std::cout << "magellan experiment: world " << r.world << ", layout " << (a.o.layout.empty() ? "as taught" : a.o.layout)
            << ", people " << a.people << ", seed " << a.o.seed
            << (a.o.block.empty() ? "" : ", door " + a.o.block + " closed after teaching")
            << (a.o.reopen_after >= 0 ? " (opened after task " + std::to_string(a.o.reopen_after) + ")" : "")
            << (r.faults.empty() ? "" : ", faults after teaching: " + fault_list(r.faults)) << "\n\n";
  print_tasks(r);
  print_summary(a, r);
  if (r.run_id != 0) std::cout << "link changes recorded in " << a.o.db << " (run " << r.run_id << ")\n";
  if (!a.json.empty()) write_json(a, r);
  if (!a.csv.empty()) write_csv(a.csv, r);
  if (!a.record.empty()) std::cout << "recorded the run into " << a.record << '\n';
}

}  // namespace

void add_experiment_command(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "experiment", "The paper's navigation experiments: the world's tasks from unknown start poses, people walking");
  cmd->add_option("--world", args->o.world, "World file, or a built-in world name")->capture_default_str();
  cmd->add_option("--db", args->o.db, "Database: the map is loaded from it, or taught into it; link changes recorded");
  cmd->add_option("--tasks", args->tasks, "all, or the first N tasks")->capture_default_str();
  cmd->add_option("--layout", args->o.layout, "Furniture layout applied after teaching (e.g. rearranged)");
  cmd->add_option("--block", args->o.block, "Door closed after teaching");
  cmd->add_option("--reopen-after", args->o.reopen_after, "Open the blocked door again after this many tasks")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--kidnap-at", args->o.kidnap_at_s, "Seconds into each task at which the robot is carried to another room")
      ->check(finite_in(0.0, 1e6));
  cmd->add_option("--repeat", args->o.repeat, "Run the task list this many times")
      ->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--people", args->people, "People walking: on or off")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  cmd->add_option("--seed", args->o.seed, "Seed of the simulator and of the start poses")
      ->capture_default_str()->check(seed_number());
  cmd->add_option("--json", args->json, "Also write the figures as JSON to this file");
  cmd->add_option("--csv", args->csv, "Write one row per task as CSV to this file");
  cmd->add_option("--events", args->events,
                  "Write every step of every task (as `magellan navigate` prints them: recognitions, plans, "
                  "traversals, confidence changes, lost robots) to this file, one line each, led by the task number");
  add_fault_option(cmd, &args->faults);
  add_record_option(*cmd, args->record);
  cmd->callback([args] { run(*args); });
}

}  // namespace magellan::app

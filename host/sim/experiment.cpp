#include "host/sim/experiment.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "hal/io/robot_config_file.hpp"
#include "hal/sim/world_geometry.hpp"
#include "host/link_log.hpp"
#include "host/map_database.hpp"
#include "host/report.hpp"
#include "host/sim/free_space.hpp"
#include "host/sim/teaching.hpp"

namespace magellan::host::sim {

namespace core = controller::core;
using core::Event;
using core::EventType;

namespace {
template <class T>
T total(const std::vector<TaskRecord>& tasks, T TaskRecord::*field) {
  T sum{};
  for (const TaskRecord& t : tasks) sum += t.*field;
  return sum;
}
}  // namespace

int ExperimentResult::succeeded() const {
  int n = 0;
  for (const TaskRecord& t : tasks) n += t.succeeded ? 1 : 0;
  return n;
}

int ExperimentResult::collisions() const { return total(tasks, &TaskRecord::collisions); }
double ExperimentResult::people_waited_s() const { return total(tasks, &TaskRecord::people_waited_s); }
int ExperimentResult::people_turned_back() const { return total(tasks, &TaskRecord::people_turned_back); }

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string name_of(const core::Controller& ctl, controller::base::PlaceId p) {
  return p.valid() ? std::string(ctl.map().place(p).name.view()) : std::string("-");
}
std::string link_name(const core::Controller& ctl, controller::base::LinkId l) {
  if (!l.valid()) return "-";
  const auto& k = ctl.map().link(l);
  return name_of(ctl, k.from) + " -> " + name_of(ctl, k.to);
}

// One line per step worth showing (magellan navigate prints them).
std::string describe(const Event& e, const core::Controller& ctl) {
  std::ostringstream s;
  const double t = static_cast<double>(e.timestamp_us) * 1e-6;
  s << "t=" << fixed(t, 1) << "s ";
  if (const auto* m = e.get<core::Recognized>()) {
    s << "recognized: " << controller::recognition::to_string(m->result.status) << " " << (m->place_name.empty() ? "-" : std::string(m->place_name.view()))
      << " (margin " << m->result.margin << (m->result.resolved_by_prior ? ", resolved by the pose prior" : "");
    const controller::recognition::PoseUncertainty& u = m->result.uncertainty;
    if (u.valid && m->result.status == controller::recognition::RecognitionStatus::kRecognized)
      s << ", +-" << fixed(u.major_m * kInchesPerMetre, 0) << " in along " << fixed(u.major_direction_rad * kDeg, 0)
        << " deg" << (u.flat ? ", flat" : "");
    s << ")";
  } else if (const auto* m = e.get<core::Localized>()) {
    if (m->by_odometry) s << "nearest place " << name_of(ctl, m->place) << " by the registered pose";
    else s << "localized at " << name_of(ctl, m->place) << (m->global ? " (global)" : " (with pose prior)")
      << (m->resolved ? ", ambiguity resolved" : "") << (m->hypothesis ? ", a hypothesis among look-alikes" : "")
      << (m->start.valid() ? ", so the start was " + name_of(ctl, m->start) : std::string());
  } else if (const auto* m = e.get<core::RoutePlanned>()) {
    s << (m->replans == 0 ? "plan: " : "re-plan: ") << name_of(ctl, m->from);
    for (int i = 0; i < m->route.count; ++i) {
      const auto& l = ctl.map().link(m->route.links[i]);
      s << " -(" << fixed(l.confidence, 2) << ")-> " << name_of(ctl, l.to);
    }
    s << "  cost " << fixed(m->route.cost, 2);
  } else if (const auto* m = e.get<core::LinkStarted>()) {
    s << "traverse " << link_name(ctl, m->link) << " (confidence " << fixed(m->confidence, 2) << ", limit "
      << fixed(m->time_limit_s, 0) << " s)";
  } else if (const auto* m = e.get<core::LinkTraversed>()) {
    s << (m->success ? "arrival confirmed: " : "traversal failed: ") << link_name(ctl, m->link)
      << (m->success ? "" : std::string(" (") + to_string(m->failure) + ")") << ", " << fixed(m->distance_m, 1)
      << " m in " << fixed(m->seconds, 0) << " s";
  } else if (const auto* m = e.get<core::LinkConfidenceChanged>()) {
    s << "link " << name_of(ctl, m->from) << " -> " << name_of(ctl, m->to) << " " << fixed(m->before, 3) << " -> "
      << fixed(m->after, 3) << " (" << controller::navigation::to_string(m->reason) << ")";
  } else if (const auto* m = e.get<core::LostDetected>()) {
    s << "lost (" << to_string(m->reason) << "): stop and recognize globally";
  } else if (const auto* m = e.get<core::SweepFailed>()) {
    s << "sweep failed: " << to_string(m->reason);
  } else if (const auto* m = e.get<core::RoomChanged>()) {
    s << "room " << ctl.map().room(m->room).name.view();
  } else if (const auto* m = e.get<core::NavigationFinished>()) {
    s << "finished: " << to_string(m->outcome) << " at " << name_of(ctl, m->goal) << ", " << m->links << " links, "
      << m->failures << " failures, " << m->replans << " plans";
  } else {
    return {};
  }
  return s.str();
}

// The cheapest route over the world's links as taught (cost 1 / confidence): the route a
// task needs before anything is learned.
std::vector<std::pair<int, int>> taught_route(const hal::sim::World& w, int from, int to) {
  const std::size_t n = w.places.size();
  std::vector<double> d(n, 1e18);
  std::vector<int> prev(n, -1);
  std::vector<bool> done(n, false);
  d[static_cast<std::size_t>(from)] = 0;
  for (std::size_t it = 0; it < n; ++it) {
    int u = -1;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && (u < 0 || d[i] < d[static_cast<std::size_t>(u)])) u = static_cast<int>(i);
    if (u < 0 || d[static_cast<std::size_t>(u)] >= 1e18) break;
    done[static_cast<std::size_t>(u)] = true;
    for (const hal::sim::Link& l : w.links) {
      const int a = w.place_index(l.from), b = w.place_index(l.to);
      auto relax = [&](int x, int y) {
        if (x != u) return;
        const double nd = d[static_cast<std::size_t>(u)] + 1.0 / l.confidence;
        if (nd < d[static_cast<std::size_t>(y)]) d[static_cast<std::size_t>(y)] = nd, prev[static_cast<std::size_t>(y)] = x;
      };
      relax(a, b);
      if (l.bidirectional) relax(b, a);
    }
  }
  std::vector<std::pair<int, int>> route;
  for (int p = to; p != from && prev[static_cast<std::size_t>(p)] >= 0; p = prev[static_cast<std::size_t>(p)])
    route.insert(route.begin(), {prev[static_cast<std::size_t>(p)], p});
  return route;
}

struct Run {
  const ExperimentOptions& o;
  const ExperimentSink& sink;
  hal::sim::Simulator sim;
  core::Controller ctl;
  RunLoop loop;
  std::unique_ptr<LinkLog> log;
  ExperimentResult res;
  std::vector<std::pair<std::string, std::string>> blocked;  // place names, both directions

  Run(const ExperimentOptions& opt, const ExperimentSink& s, const hal::sim::World& w)
      : o(opt), sink(s),
        sim(w, hal::io::default_robot_config(), hal::sim::default_sim_config(), opt.seed),
        ctl(sim.config(), options_for(w)),
        loop(sim, ctl) {}

  bool is_blocked(controller::base::LinkId l) const {
    const auto& k = ctl.map().link(l);
    for (const auto& [a, b] : blocked)
      if (name_of(ctl, k.from) == a && name_of(ctl, k.to) == b) return true;
    return false;
  }
};

void prepare_map(Run& r) {
  const hal::sim::World& w = r.sim.world();
  if (!r.o.db.empty() && has_taught_map(r.o.db)) {
    MapExpectation expected = expectation_of(w);
    if (!r.o.trip_to.empty()) {  // one trip (`navigate`): the map needs its places, not all the world's
      expected.places = {r.o.trip_to};
      if (!r.o.trip_from.empty()) expected.places.push_back(r.o.trip_from);
    }
    load_taught_map(r.o.db, expected, r.ctl);
    r.res.loaded = true;
    const core::Snapshot& s = r.ctl.snapshot();
    r.loop.run_until([&] { return !s.similarity_pending; }, 100000, nullptr);
    return;
  }
  Progress progress("teaching " + w.name, 1000);
  auto on_progress = [&](int d, int t) { progress.update(static_cast<std::uint64_t>(d * 1000 / t)); };
  if (r.o.db.empty()) {
    const TeachReport rep = teach_world(r.sim, r.loop, on_progress);
    apply_network(r.loop, rep, nullptr);
    return;
  }
  TeachingWriter writer(r.o.db, false, RunInfo{w.name, r.o.seed, "teach (experiment)"});
  const auto persist = [&](const Event& e) { writer.on_event(e, r.ctl); };
  const TeachReport rep = teach_world(r.sim, r.loop, on_progress, persist);
  apply_network(r.loop, rep, persist);
  writer.finish(r.ctl);
}

void find_blocked(Run& r) {
  const hal::sim::World& w = r.sim.world();
  const hal::sim::Door* door = nullptr;
  for (const hal::sim::Door& d : w.doors)
    if (d.name == r.o.block) door = &d;
  if (!door) throw std::runtime_error("unknown door '" + r.o.block + "' in world '" + w.name + "'");
  for (const hal::sim::Link& l : w.links) {
    const hal::Segment s{w.find_place(l.from)->pose.translation(), w.find_place(l.to)->pose.translation()};
    if (!hal::sim::segments_intersect(s, door->span)) continue;
    r.blocked.push_back({l.from, l.to});
    r.res.blocked_links.push_back(l.from + " -> " + l.to);
    if (l.bidirectional) {
      r.blocked.push_back({l.to, l.from});
      r.res.blocked_links.push_back(l.to + " -> " + l.from);
    }
  }
}

// The gap a robot set down at q leaves to the nearest person walking (negative: on them).
double gap_to_people(const Run& r, hal::Vec2 q) {
  const double radius = r.sim.config().base.radius_m;
  double gap = 1e9;
  for (const hal::sim::PersonState& s : r.sim.people()) gap = std::min(gap, (s.position - q).norm() - radius - s.radius_m);
  return gap;
}

hal::Pose2 start_pose(Run& r, const hal::sim::Place& p, hal::Rng& rng) {
  // Near the place's centre (within 0.15 m), heading unknown, clear of furniture -- and of
  // people: whoever sets the robot down does not put it on somebody's feet (the contact would
  // be counted against a robot that has not moved). With someone standing there, a little
  // farther out (within 0.6 m, as far as recognition trials start), else where the gap is
  // widest.
  constexpr double kPeopleGap_m = 0.1;
  const std::vector<hal::Segment> solids = hal::sim::solid_segments(r.sim.world(), r.sim.world().furniture);
  hal::Vec2 widest = p.pose.translation();
  double widest_gap = -1e9;
  for (int attempt = 0; attempt < 40; ++attempt) {
    const double reach = attempt < 20 ? 0.15 : 0.6;
    const double a = rng.uniform(-hal::kPi, hal::kPi), d = rng.uniform(0.0, reach);
    const hal::Vec2 q{p.pose.x + d * std::cos(a), p.pose.y + d * std::sin(a)};
    if (hal::sim::clearance(solids, q) < 0.3) continue;
    const double gap = gap_to_people(r, q);
    if (gap >= kPeopleGap_m) return {q.x, q.y, rng.uniform(-hal::kPi, hal::kPi)};
    if (gap > widest_gap) widest_gap = gap, widest = q;
  }
  return {widest.x, widest.y, rng.uniform(-hal::kPi, hal::kPi)};
}

void kidnap(Run& r, hal::Rng& rng) {
  // Carried to a place of another room, set down near its centre with any heading.
  const hal::sim::World& w = r.sim.world();
  const hal::sim::Room* here = w.room_at(r.sim.truth().pose.translation());
  std::vector<const hal::sim::Place*> others;
  for (const hal::sim::Place& p : w.places)
    if (!here || p.room != here->name) others.push_back(&p);
  if (others.empty()) return;
  const hal::sim::Place& p = *others[rng.below(others.size())];
  put_down(r.sim, start_pose(r, p, rng));
}

// What a task's events tell: the records the figures are made of.
struct TaskWatch {
  TaskRecord& t;
  Run& r;
  bool first_recognition = true;
  bool start_decided = false;  // the start was told (rightly or not), or never will be
  bool driven = false;         // a link was started in this task
  bool finished = false;
  std::uint64_t kidnap_us = 0;

  hal::Pose2 truth_in(controller::base::RoomId room) const {
    return to_room_frame(r.sim.world(), std::string(r.ctl.map().room(room).name.view()), r.sim.truth().pose);
  }
  void on(const Event& e) {
    if (const auto* m = e.get<core::Recognized>()) {
      if (m->result.status != controller::recognition::RecognitionStatus::kRecognized) {
        if (first_recognition) first_recognition = false;
        return;
      }
      const hal::Pose2 truth = truth_in(m->result.room);
      const double err_in = (m->pose.translation() - truth.translation()).norm() * kInchesPerMetre;
      const double err_deg = std::abs(hal::wrap_angle(m->pose.theta - truth.theta)) * kDeg;
      if (first_recognition) {
        first_recognition = false;
        t.start_recognized = std::string(m->place_name.view()) == t.from;
        start_decided = true;
        if (t.start_recognized) t.start_identified_by = "recognized";
        t.start_err_in = err_in, t.start_err_deg = err_deg;
      }
      t.arrival_err_in = err_in, t.arrival_err_deg = err_deg;
    } else if (const auto* m = e.get<core::Localized>()) {
      t.visited.push_back(name_of(r.ctl, m->place));
      // A start the first answer left open, settled later (not after a kidnap: that start is
      // where the robot was carried to).
      if (!start_decided && kidnap_us == 0 && m->start.valid()) {
        start_decided = true;
        if (name_of(r.ctl, m->start) == t.from) t.start_identified_by = driven ? "arrival" : "short move";
      }
    } else if (const auto* m = e.get<core::LinkStarted>()) {
      driven = true;
      if (r.is_blocked(m->link)) t.used_blocked = true;
    } else if (const auto* m = e.get<core::LinkTraversed>()) {
      if (!m->success && r.is_blocked(m->link)) ++t.blocked_failures;
      // A failed traversal after a kidnap also stops the robot and has it recognize again.
      if (!m->success && kidnap_us != 0 && t.noticed_after_s < 0)
        t.noticed_after_s = static_cast<double>(e.timestamp_us - kidnap_us) * 1e-6;
    } else if (const auto* m = e.get<core::LinkConfidenceChanged>()) {
      r.res.changes.push_back({t.index, name_of(r.ctl, m->from), name_of(r.ctl, m->to),
                               controller::navigation::to_string(m->reason), m->before, m->after});
    } else if (e.get<core::LostDetected>()) {
      if (kidnap_us != 0 && t.noticed_after_s < 0)
        t.noticed_after_s = static_cast<double>(e.timestamp_us - kidnap_us) * 1e-6;
    } else if (const auto* m = e.get<core::NavigationFinished>()) {
      finished = true;
      t.outcome = to_string(m->outcome);
      t.succeeded = m->outcome == core::NavOutcome::kArrived;
      t.links = m->links, t.failures = m->failures, t.replans = m->replans;
    }
  }
};

void run_task(Run& r, TaskRecord& t, ContactWatch& contacts) {
  const hal::sim::World& w = r.sim.world();
  hal::Rng rng(r.o.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(t.index) + 1);
  const hal::sim::Place* from = w.find_place(t.from);
  const hal::sim::Place* to = w.find_place(t.to);
  if (!to) throw std::runtime_error("unknown place '" + t.to + "'");
  const hal::Pose2 start = from ? start_pose(r, *from, rng) : w.start;
  put_down(r.sim, start);
  contacts.rebuild(w);
  const int contacts0 = contacts.contacts();
  const FreeSpace free(w, r.sim.config().base.radius_m, 0.05);
  t.shortest_m = free.shortest_m(start.translation(), to->pose.translation());
  const double dist0 = r.sim.stats().distance_m;
  const double waited0 = r.sim.stats().people_kept_waiting_s;
  const std::uint64_t turned0 = r.sim.stats().people_turned_back;
  const std::uint64_t t0 = r.sim.now_us();
  TaskWatch watch{t, r};
  if (!r.ctl.submit(core::command::navigate_to(t.to, static_cast<std::uint32_t>(t.index + 1))))
    throw std::runtime_error("the controller's inbox is full");
  const auto sink = [&](const Event& e) {
    watch.on(e);
    if (r.log) r.log->on_event(e, r.ctl);
    if (r.sink) {
      const std::string text = describe(e, r.ctl);
      r.sink(t.index, e, text);
    }
  };
  bool kidnapped = false;
  const auto limit = static_cast<std::uint64_t>(r.o.task_timeout_s * 1e6);
  while (!watch.finished && r.sim.now_us() - t0 < limit) {
    r.loop.step(sink);
    contacts.step(r.sim);
    if (!kidnapped && r.o.kidnap_at_s >= 0 && static_cast<double>(r.sim.now_us() - t0) * 1e-6 >= r.o.kidnap_at_s) {
      kidnapped = true;
      kidnap(r, rng);
      watch.kidnap_us = r.sim.now_us();
      t.kidnapped_at_s = static_cast<double>(r.sim.now_us() - t0) * 1e-6;
    }
  }
  if (!watch.finished) {
    r.ctl.submit(core::command::cancel_navigation());
    r.loop.run_until([&] { return watch.finished; }, 100, sink);
    t.outcome = "timed out";
    t.succeeded = false;
  }
  t.collisions = contacts.contacts() - contacts0;
  t.path_m = r.sim.stats().distance_m - dist0;
  t.people_waited_s = r.sim.stats().people_kept_waiting_s - waited0;
  t.people_turned_back = static_cast<int>(r.sim.stats().people_turned_back - turned0);
  t.sim_s = static_cast<double>(r.sim.now_us() - t0) * 1e-6;
  t.path_ratio = t.shortest_m > 0 ? t.path_m / t.shortest_m : -1.0;
  const double offset_m = (r.sim.truth().pose.translation() - to->pose.translation()).norm();
  t.arrival_offset_in = offset_m * kInchesPerMetre;
  // The executive's word is not the figure: an arrival counts when the robot truly stands where
  // the goal place is recognized, within the search window of its centre (the truth, as for
  // contacts). A robot that says "arrived" farther off -- confirmed by a wrong recognition, or
  // carried away during its confirming sweep -- made a false arrival.
  if (t.succeeded && offset_m > r.ctl.options().recognition_window_m()) {
    t.succeeded = false;
    t.outcome = kFalseArrival;
  }
}

std::vector<TaskRecord> task_list(const ExperimentOptions& o, const hal::sim::World& w) {
  std::vector<TaskRecord> list;
  if (!o.trip_to.empty()) {
    list.push_back({});
    list.back().from = o.trip_from, list.back().to = o.trip_to;
    return list;
  }
  const int n = o.task_limit > 0 ? std::min<int>(o.task_limit, static_cast<int>(w.tasks.size()))
                                 : static_cast<int>(w.tasks.size());
  for (int k = 0; k < o.repeat; ++k)
    for (int i = 0; i < n; ++i) {
      TaskRecord t;
      t.index = static_cast<int>(list.size());
      t.from = w.tasks[static_cast<std::size_t>(i)].from, t.to = w.tasks[static_cast<std::size_t>(i)].to;
      list.push_back(t);
    }
  if (list.empty()) throw std::runtime_error("world '" + w.name + "' has no [[task]]");
  return list;
}

void attempts_before_reroute(Run& r) {
  // Failures on the blocked links until the first task whose taught route crosses the door
  // and that arrived without trying it.
  const hal::sim::World& w = r.sim.world();
  int failures = 0;
  for (const TaskRecord& t : r.res.tasks) {
    bool needs = false;
    for (const auto& [a, b] : taught_route(w, w.place_index(t.from), w.place_index(t.to)))
      for (const auto& [x, y] : r.blocked)
        if (w.places[static_cast<std::size_t>(a)].name == x && w.places[static_cast<std::size_t>(b)].name == y) needs = true;
    if (needs && !t.used_blocked && t.succeeded) {
      r.res.attempts_before_reroute = failures;
      return;
    }
    failures += t.blocked_failures;
  }
}

}  // namespace

ExperimentResult run_experiment(const ExperimentOptions& o, const ExperimentSink& sink) {
  const hal::sim::World world = hal::sim::load_world(o.world);
  Run r(o, sink, world);
  r.res.world = world.name;
  const std::unique_ptr<TickObserver> observer = o.observe ? o.observe(r.ctl) : nullptr;
  r.loop.observe(observer.get());
  if (!o.trip_from.empty() && !world.find_place(o.trip_from))
    throw std::runtime_error("unknown place '" + o.trip_from + "'");
  if (!o.trip_to.empty() && !world.find_place(o.trip_to)) throw std::runtime_error("unknown place '" + o.trip_to + "'");
  prepare_map(r);
  if (!o.db.empty()) {
    std::ostringstream opts;
    opts << "experiment --world " << o.world << " --seed " << o.seed;
    if (!o.block.empty()) opts << " --block " << o.block;
    r.log = std::make_unique<LinkLog>(o.db, RunInfo{world.name, o.seed, opts.str()});
    r.res.run_id = r.log->run_id();
  }
  r.sim.set_people_enabled(o.people);
  if (!o.layout.empty()) r.sim.apply_layout(o.layout);
  r.res.faults = world.faults;
  r.res.faults.insert(r.res.faults.end(), o.faults.begin(), o.faults.end());
  if (!r.res.faults.empty()) r.sim.inject_faults(r.res.faults);
  if (!o.block.empty()) {
    find_blocked(r);
    r.sim.set_door(o.block, true);
  }
  r.res.tasks = task_list(o, world);
  ContactWatch contacts(r.sim.config().base.radius_m);
  const auto w0 = std::chrono::steady_clock::now();
  for (TaskRecord& t : r.res.tasks) {
    run_task(r, t, contacts);
    if (!o.block.empty() && o.reopen_after >= 0 && t.index + 1 == o.reopen_after) r.sim.set_door(o.block, false);
  }
  r.res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  if (observer) observer->finish();
  if (!o.block.empty()) attempts_before_reroute(r);
  return r.res;
}

}  // namespace magellan::host::sim

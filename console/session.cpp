#include "console/session.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "console/format.hpp"
#include "hal/io/robot_config_file.hpp"
#include "host/map_database.hpp"
#include "host/sim/teaching.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"

namespace magellan::console {

namespace cc = controller::core;
namespace command = controller::core::command;

namespace {

// Room for what an operator teaches beyond what is stored: the controller reserves every
// slot up front and refuses a place beyond them.
cc::ControllerOptions sized_for_stored(cc::ControllerOptions o, const std::string& db_path) {
  if (!std::filesystem::exists(db_path)) return o;
  storage::Database db(db_path, storage::OpenMode::kReadOnly);
  storage::MapStore maps(db);
  const int rooms = static_cast<int>(maps.room_names().size());
  const int places = static_cast<int>(maps.place_names().size());
  const int links = static_cast<int>(storage::NetworkStore(db).read_links().size());
  o.max_rooms = std::min(cc::kMaxRooms, std::max(o.max_rooms, rooms + 4));
  o.max_places = std::min(cc::kMaxPlaces, std::max(o.max_places, places + 32));
  o.max_links = std::min(cc::kMaxLinks, std::max(o.max_links, links + 64));
  o.inbox_capacity = std::max(o.inbox_capacity, 64);
  return o;
}

}  // namespace

Session::Session(const SessionOptions& o) : db_path_(o.db_path), robot_(hal::io::default_robot_config()) {
  status_.db_path = o.db_path;
  if (o.world.empty())
    open_for_inspection(o);
  else
    open_world(o);
  history_ = std::make_unique<LinkHistory>(db_path_);
}

Session::~Session() = default;

void Session::open_for_inspection(const SessionOptions& o) {
  if (!host::has_taught_map(o.db_path))
    throw std::runtime_error(o.db_path + ": holds no taught map to inspect (teach one with `magellan "
                             "teach`, or pass --world to teach in the console)");
  ctl_options_ = sized_for_stored(cc::ControllerOptions{}, o.db_path);
  ctl_ = std::make_unique<cc::Controller>(robot_, ctl_options_);
  load_map();
  status_.rate = Rate::kPaused;
  note(cc::Severity::kInfo, "inspecting " + o.db_path + " (read only, no robot)");
}

void Session::open_world(const SessionOptions& o) {
  hal::sim::World world = hal::sim::load_world(o.world);
  status_.world = world.name;
  ctl_options_ = sized_for_stored(host::sim::options_for(world), o.db_path);
  sim_ = std::make_unique<hal::sim::Simulator>(std::move(world), robot_, hal::sim::default_sim_config(), o.seed);
  sim_->set_people_enabled(o.people);
  ctl_ = std::make_unique<cc::Controller>(robot_, ctl_options_);
  load_map();  // before the writer: a file refused here is left as it was
  writer_ = std::make_unique<host::MapWriter>(o.db_path, host::RunInfo{sim_->world().name, o.seed, o.command_line});
  loop_ = std::make_unique<host::RunLoop>(*sim_, *ctl_);
  status_.rate = Rate::kRealTime;
  // The operator tells the robot where it was switched on, as the paper's operators did.
  const std::string room = room_of_robot();
  if (!room.empty()) tell_pose_in(room);
}

void Session::load_map() {
  if (!host::load_taught_map(db_path_, {status_.world, {}}, *ctl_)) return;
  const auto& map = ctl_->map();
  if (sim_)
    for (const auto r : controller::map::rooms(map))
      if (!sim_->world().find_room(map.room(r).name.view()))
        throw std::runtime_error(db_path_ + ": holds room '" + std::string(map.room(r).name.view()) +
                                 "', which world '" + status_.world + "' does not have (taught from another "
                                 "world?); pass --db with another file");
  note(cc::Severity::kInfo, format("loaded from %s: %d rooms, %d places, %d links", db_path_.c_str(),
                                   map.room_count(), map.place_count(), map.link_count()));
}

void Session::reload() {
  // The pose the old controller believed (or, not having ticked yet, was handed).
  const hal::Pose2 pose = ctl_->snapshot().ticks == 0 && carried_pose_ ? *carried_pose_ : ctl_->snapshot().odometry.pose;
  const std::string room = active_room();
  book_.drop_pending("the controller was reloaded", false);
  journal_.forget_map_results();
  loop_.reset();
  ctl_ = std::make_unique<cc::Controller>(robot_, ctl_options_);
  load_map();
  if (sim_) {
    loop_ = std::make_unique<host::RunLoop>(*sim_, *ctl_);
    // The new controller starts where the old one believed the robot was.
    if (!room.empty()) submit(command::set_pose(pose, room));
    carried_pose_ = pose;
  }
  ++status_.generation;
}

View Session::view() const {
  return View{*ctl_, sim_.get(), journal_, book_, *history_, status_};
}

bool Session::busy() const {
  const cc::Snapshot& s = ctl_->snapshot();
  return s.activity != cc::Activity::kIdle || s.motion != controller::motion::MotionMode::kIdle ||
         s.nav_phase != cc::NavPhase::kIdle;
}

std::string Session::active_room() const {
  const auto r = ctl_->snapshot().active_room;
  return r.valid() ? std::string(ctl_->map().room(r).name.view()) : told_room_;
}

std::string Session::room_of_robot() const {
  if (!sim_) return "";
  const hal::sim::Room* r = sim_->world().room_at(sim_->truth().pose.translation());
  return r ? r->name : "";
}

void Session::note(cc::Severity s, const std::string& text) {
  journal_.note(s, status_.ticks, sim_ ? static_cast<double>(sim_->now_us()) * 1e-6 : 0.0, text);
}

int Session::frame(double elapsed_s, const std::function<bool()>& before_tick) {
  if (!sim_) return 0;
  int n = pacer_.ticks_for(status_.rate, elapsed_s, robot_.period_s());
  if (step_requested_) n = std::max(n, 1);
  step_requested_ = false;
  const auto start = std::chrono::steady_clock::now();
  const Rate rate = status_.rate;
  int done = 0;
  for (; done < n; ++done) {
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (rate == Rate::kMax && spent > Pacer::kMaxRateBudget_s) break;
    if (before_tick && !before_tick()) break;
    if (status_.rate != rate) break;  // a script line changed the rate: it holds from the next frame
    tick();
  }
  measure_rates(elapsed_s);
  return done;
}

void Session::measure_rates(double wall_s) {
  rate_window_.wall_s += wall_s;
  if (rate_window_.wall_s < 1.0) return;
  status_.ticks_per_second = rate_window_.ticks / rate_window_.wall_s;
  status_.tick_ms_max = rate_window_.tick_max_s * 1e3;
  rate_window_ = {};
}

void Session::tick() {
  recognizing_ = ctl_->snapshot().activity == cc::Activity::kRecognizing;
  loop_->step([this](const cc::Event& e) { on_event(e); });
  const double t = loop_->last_tick_seconds();
  if (recognizing_) job_seconds_ += t;
  if (ctl_->snapshot().activity != cc::Activity::kRecognizing) job_seconds_ = 0.0;
  book_.after_tick();
  ++status_.ticks;
  ++rate_window_.ticks;
  rate_window_.tick_max_s = std::max(rate_window_.tick_max_s, t);
}

void Session::on_event(const cc::Event& e) {
  try {
    writer_->on_event(e, *ctl_);
  } catch (const std::exception& x) {
    note(cc::Severity::kError, std::string("database: ") + x.what());
  }
  std::optional<hal::Pose2> truth;
  if (const auto* r = e.get<cc::Recognized>(); r && r->result.room.valid()) {
    const std::string room(ctl_->map().room(r->result.room).name.view());
    if (sim_->world().find_room(room)) truth = host::sim::to_room_frame(sim_->world(), room, sim_->truth().pose);
  }
  // The tick that emitted the event was one of the job's (its time is known by now).
  const double job_s = job_seconds_ + (recognizing_ ? loop_->last_tick_seconds() : 0.0);
  journal_.record(e, *ctl_, status_.ticks + 1, job_s, truth);  // the tick in progress
  book_.answer(e);
}

}  // namespace magellan::console

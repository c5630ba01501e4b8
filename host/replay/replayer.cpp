#include "host/replay/replayer.hpp"

#include <bit>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "hal/io/robot_config_file.hpp"
#include "hal/replay/byte_io.hpp"
#include "hal/replay/header_codec.hpp"
#include "hal/replay/replay_backend.hpp"
#include "host/map_database.hpp"
#include "host/replay/command_codec.hpp"
#include "host/replay/option_table.hpp"
#include "host/run_loop.hpp"

namespace magellan::host::replay {

using hal::replay::ReplayBackend;
namespace core = controller::core;

namespace {

std::string hex64(std::uint64_t v) { return hex(v); }

std::string real(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v << " (" << hex64(std::bit_cast<std::uint64_t>(v)) << ")";
  return s.str();
}

// The first field of the command frames that differs (doubles bit for bit).
std::optional<Divergence> compare(const hal::CommandFrame& rec, const hal::CommandFrame& got) {
  auto d = [](const char* f, double a, double b) -> std::optional<Divergence> {
    if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return std::nullopt;
    return Divergence{0, std::string("command_frame.") + f, real(a), real(b)};
  };
  auto flag = [](const char* f, bool a, bool b) -> std::optional<Divergence> {
    if (a == b) return std::nullopt;
    return Divergence{0, std::string("command_frame.") + f, a ? "true" : "false", b ? "true" : "false"};
  };
  if (rec.timestamp_us != got.timestamp_us)
    return Divergence{0, "command_frame.timestamp_us", std::to_string(rec.timestamp_us), std::to_string(got.timestamp_us)};
  for (auto r : {d("translation_mps", rec.translation_mps, got.translation_mps),
                 d("steering_radps", rec.steering_radps, got.steering_radps),
                 d("turret_radps", rec.turret_radps, got.turret_radps),
                 flag("define_position", rec.define_position, got.define_position),
                 d("define_x_m", rec.define_x_m, got.define_x_m), d("define_y_m", rec.define_y_m, got.define_y_m),
                 flag("define_angle", rec.define_angle, got.define_angle),
                 d("define_steering_rad", rec.define_steering_rad, got.define_steering_rad),
                 d("define_turret_rad", rec.define_turret_rad, got.define_turret_rad)})
    if (r) return r;
  return std::nullopt;
}

// The first option whose rebuilt value differs from the recorded one ("" when none).
std::string options_note(const hal::replay::LogHeader& h, const core::ControllerOptions& o) {
  const auto table = option_table(o);
  if (hal::replay::options_hash(table) == h.options_hash) return "";
  for (const auto& e : table)
    for (const auto& r : h.options)
      if (r.path == e.path && r.value != e.value)
        return "controller option " + e.path + " differs from the recorded one";
  return "the controller options hash to " + hex64(hal::replay::options_hash(table)) + ", the log's to " +
         hex64(h.options_hash);
}

void load_map(const hal::replay::LogHeader& h, const std::string& db_arg, core::Controller& ctl) {
  if (h.map_hash == 0) return;
  const std::string db = db_arg.empty() ? h.map_database : db_arg;
  if (db.empty()) throw std::runtime_error("the log's run loaded a map, but names no database: give --db");
  if (!load_taught_map(db, MapExpectation{h.world, {}}, ctl))
    throw std::runtime_error(db + ": holds no taught map, and the log's run loaded one");
  if (ctl.map().state_hash() != h.map_hash)
    throw std::runtime_error(db + ": its map (hash " + hex64(ctl.map().state_hash()) +
                             ") is not the one the log's run loaded (hash " + hex64(h.map_hash) +
                             "); a run that learned into the file (navigate, experiment, localize --adapt on) "
                             "changed it: replay against a copy taken before the run (--db)");
}

// Submits the record's commands; a command the inbox refuses is a divergence.
std::optional<Divergence> submit_all(const hal::replay::TickRecord& rec, const std::string& log, core::Controller& ctl) {
  hal::replay::ByteReader r(rec.command_bytes, log + ": record " + std::to_string(rec.tick));
  for (std::uint16_t i = 0; i < rec.command_count; ++i)
    if (!ctl.submit(decode_command(r)))
      return Divergence{rec.tick, "inbox", "command " + std::to_string(i) + " taken", "refused (inbox full)"};
  if (!r.done()) r.fail("commands", "are followed by " + std::to_string(r.rest().size()) + " bytes");
  return std::nullopt;
}

// The state hash where the recorder takes it: right after the tick, before the events are
// drained (the hash counts the outbox).
class HashProbe : public TickObserver {
 public:
  void before_tick(const hal::SensorFrame&, const core::Controller&) override {}
  void after_tick(const hal::CommandFrame&, const core::Controller& c) override { hash = c.state_hash(); }
  std::uint64_t hash = 0;
};

}  // namespace

std::string hex(std::uint64_t v) {
  char s[19];
  std::snprintf(s, sizeof s, "0x%016llx", static_cast<unsigned long long>(v));
  return s;
}

ReplayResult replay(const std::string& log_path, const ReplayOptions& o) {
  ReplayBackend backend(hal::replay::LogReader::open(log_path), hal::io::default_robot_config());
  ReplayResult res;
  res.header = backend.reader().header();
  core::ControllerOptions options = options_from(res.header.options);
  for (const std::string& s : o.set) set_option(options, s);
  res.options_note = options_note(res.header, options);
  core::Controller ctl(backend.config(), options);
  load_map(res.header, o.db, ctl);
  RunLoop loop(backend, ctl);
  HashProbe probe;
  loop.observe(&probe);
  while (!backend.at_end()) {
    const hal::replay::TickRecord rec = backend.record();
    if (rec.tick > o.until_tick) {
      res.stopped_early = true;
      break;
    }
    res.divergence = submit_all(rec, log_path, ctl);
    if (res.divergence) break;
    res.commands += rec.command_count;
    loop.step(nullptr);
    if (o.dump_tick && *o.dump_tick == rec.tick && o.on_dump) o.on_dump(ctl);
    res.divergence = compare(rec.command, backend.written());
    res.last_state_hash = probe.hash;
    if (!res.divergence && res.last_state_hash != rec.state_hash)
      res.divergence = Divergence{0, "state_hash", hex64(rec.state_hash), hex64(res.last_state_hash)};
    if (res.divergence) {
      res.divergence->tick = rec.tick;
      break;
    }
    ++res.ticks_matched;
  }
  res.tail = backend.reader().tail();
  res.tail_note = backend.reader().tail_note();
  return res;
}

std::string describe(const core::Controller& c) {
  const core::Snapshot& s = c.snapshot();
  std::ostringstream o;
  o.precision(9);
  o << "ticks: " << s.ticks << "\ntimestamp_us: " << s.timestamp_us << "\npose: " << s.odometry.pose.x << ' '
    << s.odometry.pose.y << ' ' << s.odometry.pose.theta << "\nactive_room: "
    << (s.active_room.valid() ? std::string(c.map().room(s.active_room).name.view()) : std::string("(none)"))
    << "\nactivity: " << static_cast<int>(s.activity) << "\nmotion: " << static_cast<int>(s.motion)
    << "\ngoal: " << s.goal.x << ' ' << s.goal.y << ' ' << s.goal.theta << "\nsweep_sets: " << s.sweep_sets_taken
    << " / " << s.sweep_sets_total << "\njob_work: " << s.job_work << "\njob_ticks: " << s.job_ticks
    << "\nlast_recognition: " << controller::recognition::to_string(s.last_recognition.status) << " score "
    << s.last_recognition.score << " margin " << s.last_recognition.margin
    << "\ncommands_rejected: " << s.commands_rejected << "\nevents_dropped: " << s.events_dropped
    << "\nbumps: " << s.bumps << "\nregistrations_accepted: " << s.registrations_accepted
    << "\nregistrations_rejected: " << s.registrations_rejected << "\nshort_term_grids_live: "
    << s.short_term_grids_live << "\ntranslation_scale: " << s.translation_scale << "\nrooms: "
    << c.map().room_count() << "\nplaces: " << c.map().place_count() << "\nstate_hash: " << hex64(c.state_hash())
    << '\n';
  return o.str();
}

}  // namespace magellan::host::replay

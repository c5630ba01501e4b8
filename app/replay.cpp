// `magellan replay`: replays a log recorded with --record (docs/replay.md) against a freshly
// built controller and compares every command frame and state hash. Exit status 0 when every
// tick matched, 1 at the first divergence (tick, field, both values), 2 when the log cannot
// be read (the record and the problem).
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/commands.hpp"
#include "hal/replay/log_error.hpp"
#include "host/report.hpp"
#include "host/replay/replayer.hpp"

namespace magellan::app {

namespace {

using hal::replay::LogTail;

struct ReplayArgs {
  std::string log;
  std::string db;
  std::int64_t until = -1;
  std::int64_t dump = -1;
  std::string json;
  std::vector<std::string> set;
};

const char* tail_name(LogTail t) {
  switch (t) {
    case LogTail::kOpen: return "open";
    case LogTail::kEnd: return "end_record";
    case LogTail::kCut: return "no_end_record";
    case LogTail::kPartial: return "partial_record";
  }
  return "?";
}

void write_json(const ReplayArgs& a, const host::replay::ReplayResult& r) {
  toml::table j{{"log", a.log},
                {"command", r.header.command},
                {"world", r.header.world},
                {"seed", static_cast<std::int64_t>(r.header.seed)},
                {"program_version", r.header.program_version},
                {"ticks_matched", static_cast<std::int64_t>(r.ticks_matched)},
                {"diverged", r.divergence.has_value()},
                {"stopped_early", r.stopped_early},
                {"log_end", tail_name(r.tail)},
                {"commands", static_cast<std::int64_t>(r.commands)},
                {"last_state_hash", host::replay::hex(r.last_state_hash)},
                {"options_changed", !r.options_note.empty()}};
  if (r.divergence)
    j.insert("first_divergence", toml::table{{"tick", static_cast<std::int64_t>(r.divergence->tick)},
                                             {"field", r.divergence->field},
                                             {"recorded", r.divergence->recorded},
                                             {"replayed", r.divergence->replayed}});
  host::write_json(a.json, j);
  std::cout << "wrote " << a.json << '\n';
}

void report(const ReplayArgs& a, const host::replay::ReplayResult& r) {
  if (r.divergence) {
    std::cout << r.ticks_matched << " ticks matched before the divergence\n";
    std::cerr << "magellan replay: tick " << r.divergence->tick << " diverges: " << r.divergence->field
              << " recorded " << r.divergence->recorded << ", replayed " << r.divergence->replayed << '\n';
  } else {
    std::cout << "replayed " << r.ticks_matched << " ticks, all matched (command frames and state hashes)"
              << (r.stopped_early ? ", stopped after --until" : "") << '\n';
    std::cout << "summary: " << r.ticks_matched << " ticks, " << r.commands << " operator commands, last state hash "
              << host::replay::hex(r.last_state_hash) << '\n';
  }
  if (r.tail != LogTail::kEnd && !r.stopped_early && !r.divergence) std::cout << "note: the log " << r.tail_note << '\n';
  if (!a.json.empty()) write_json(a, r);
}

void run_replay(const ReplayArgs& a) {
  check_files({{"LOG", a.log}, {"--db", a.db}}, {{"--json", a.json}});
  host::replay::ReplayOptions o;
  o.db = a.db;
  if (a.until >= 0) o.until_tick = static_cast<std::uint64_t>(a.until);
  o.set = a.set;
  bool dumped = false;
  if (a.dump >= 0) {
    o.dump_tick = static_cast<std::uint64_t>(a.dump);
    o.on_dump = [&](const controller::core::Controller& c) {
      std::cout << "snapshot after tick " << a.dump << ":\n" << host::replay::describe(c);
      dumped = true;
    };
  }
  host::replay::ReplayResult r;
  try {
    r = host::replay::replay(a.log, o);
  } catch (const hal::replay::LogError& e) {
    std::cerr << "magellan replay: " << e.what() << '\n';
    throw CLI::RuntimeError(2);
  }
  std::cout << "replaying " << a.log << ": " << r.header.command << " of " << r.header.world << ", seed "
            << r.header.seed << ", recorded by magellan " << r.header.program_version << '\n';
  if (!r.options_note.empty()) std::cout << "note: " << r.options_note << " (--set)\n";
  if (a.dump >= 0 && !dumped) std::cout << "note: tick " << a.dump << " was not replayed, nothing to dump\n";
  report(a, r);
  if (r.divergence) throw CLI::RuntimeError(1);
}

}  // namespace

void add_replay_command(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Replay a log recorded with --record: rebuild the controller from the recorded options (and\n"
      "map database), feed it the recorded sensor frames and operator commands, and compare every\n"
      "command frame and state hash. Exit 0 when all match, 1 at the first divergence, 2 for a\n"
      "log that cannot be read (docs/replay.md).");
  cmd->add_option("LOG", args->log, "The replay log")->required();
  cmd->add_option("--db", args->db, "The map database the recorded run loaded (default: the path the log names)");
  cmd->add_option("--until", args->until, "Stop after this tick (counted from 0)")->check(CLI::Range(std::int64_t{0}, INT64_MAX));
  cmd->add_option("--dump", args->dump, "Print the controller's snapshot after this tick")
      ->check(CLI::Range(std::int64_t{0}, INT64_MAX));
  cmd->add_option("--json", args->json, "Write the ticks matched and the first divergence as JSON to this file");
  cmd->add_option("--set", args->set,
                  "Change a controller option before replaying, PATH=VALUE (e.g. "
                  "localization.registration.min_score=500): where does the run diverge?");
  cmd->callback([args] { run_replay(*args); });
}

}  // namespace magellan::app

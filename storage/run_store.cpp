#include "storage/run_store.hpp"

#include <SQLiteCpp/Statement.h>
#include <cmath>

namespace magellan::storage {

namespace {

RunRecord run_from(SQLite::Statement& q) {
  return {q.getColumn(0).getInt64(),
          q.getColumn(1).getString(),
          q.getColumn(2).getString(),
          static_cast<std::uint64_t>(q.getColumn(3).getInt64()),
          q.getColumn(4).getString(),
          q.getColumn(5).getString()};
}

constexpr const char* kRunColumns =
    "SELECT id, started_at, world, seed, program_version, options FROM runs ";

}  // namespace

std::int64_t RunStore::start_run(const RunRecord& run) {
  if (run.started_at.empty()) db_.fail("a run needs its start time (ISO-8601 text)");
  return db_.guarded("cannot record the run", [&] {
    SQLite::Statement q(db_.sql(),
                        "INSERT INTO runs (started_at, world, seed, program_version, options) "
                        "VALUES (?, ?, ?, ?, ?)");
    q.bind(1, run.started_at);
    q.bind(2, run.world);
    q.bind(3, static_cast<std::int64_t>(run.seed));  // bit for bit; read back as unsigned
    q.bind(4, run.program_version);
    q.bind(5, run.options);
    q.exec();
    return db_.sql().getLastInsertRowid();
  });
}

std::optional<RunRecord> RunStore::read_run(std::int64_t id) {
  return db_.guarded("cannot read run " + std::to_string(id), [&]() -> std::optional<RunRecord> {
    SQLite::Statement q(db_.sql(), std::string(kRunColumns) + "WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) return std::nullopt;
    return run_from(q);
  });
}

std::vector<RunRecord> RunStore::read_runs() {
  return db_.guarded("cannot read the runs", [&] {
    std::vector<RunRecord> out;
    SQLite::Statement q(db_.sql(), std::string(kRunColumns) + "ORDER BY id");
    while (q.executeStep()) out.push_back(run_from(q));
    return out;
  });
}

void RunStore::add_recognition(const RecognitionRecord& r) {
  const std::string who = "recognition result of run " + std::to_string(r.run_id) + " at tick " +
                          std::to_string(r.tick);
  if (r.outcome != "recognized" && r.outcome != "ambiguous" && r.outcome != "not_recognized")
    db_.fail(who + ": outcome '" + r.outcome +
             "' is not one of recognized, ambiguous, not_recognized");
  if (!std::isfinite(r.pose.x) || !std::isfinite(r.pose.y) || !std::isfinite(r.pose.theta) ||
      !std::isfinite(r.score) || !std::isfinite(r.runner_up) || !std::isfinite(r.margin))
    db_.fail(who + ": pose and scores must be finite");
  Atomic atomic(db_);
  db_.guarded("cannot record the " + who, [&] {
    std::int64_t place = 0;
    if (!r.place.empty()) {
      SQLite::Statement find(db_.sql(), "SELECT id FROM places WHERE name = ?");
      find.bind(1, r.place);
      if (!find.executeStep()) db_.fail(who + ": no place named '" + r.place + "'");
      place = find.getColumn(0).getInt64();
    }
    SQLite::Statement q(db_.sql(),
                        "INSERT INTO recognition_results (run_id, tick, place_id, x_m, y_m, "
                        "theta_rad, score, runner_up, margin, outcome) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, r.run_id);
    q.bind(2, r.tick);
    if (place != 0)
      q.bind(3, place);
    else
      q.bind(3);
    q.bind(4, r.pose.x);
    q.bind(5, r.pose.y);
    q.bind(6, r.pose.theta);
    q.bind(7, r.score);
    q.bind(8, r.runner_up);
    q.bind(9, r.margin);
    q.bind(10, r.outcome);
    q.exec();
  });
  atomic.release();
}

std::vector<RecognitionRecord> RunStore::read_recognitions(std::int64_t run_id) {
  return db_.guarded("cannot read the recognition results", [&] {
    std::vector<RecognitionRecord> out;
    SQLite::Statement q(db_.sql(),
                        "SELECT r.run_id, r.tick, COALESCE(p.name, ''), r.x_m, r.y_m, r.theta_rad, "
                        "r.score, r.runner_up, r.margin, r.outcome FROM recognition_results r "
                        "LEFT JOIN places p ON p.id = r.place_id WHERE r.run_id = ? "
                        "ORDER BY r.tick, r.id");
    q.bind(1, run_id);
    while (q.executeStep())
      out.push_back({q.getColumn(0).getInt64(), q.getColumn(1).getInt64(),
                     q.getColumn(2).getString(),
                     {q.getColumn(3).getDouble(), q.getColumn(4).getDouble(),
                      q.getColumn(5).getDouble()},
                     q.getColumn(6).getDouble(), q.getColumn(7).getDouble(),
                     q.getColumn(8).getDouble(), q.getColumn(9).getString()});
    return out;
  });
}

}  // namespace magellan::storage

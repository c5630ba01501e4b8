#include "host/link_log.hpp"

#include <SQLiteCpp/Statement.h>
#include <filesystem>
#include <stdexcept>

#include "host/report.hpp"
#include "storage/database.hpp"
#include "storage/network_store.hpp"
#include "storage/run_store.hpp"

namespace magellan::host {

namespace core = controller::core;

struct LinkLog::Impl {
  explicit Impl(const std::string& path) : db(path, storage::OpenMode::kReadWrite) {}
  storage::Database db;
  std::int64_t run = 0;
  int written = 0;
};

LinkLog::LinkLog(const std::string& db_path, const RunInfo& run) : impl_(std::make_unique<Impl>(db_path)) {
  impl_->run = storage::RunStore(impl_->db).start_run(
      storage::RunRecord{0, utc_now(), run.world, run.seed, MAGELLAN_VERSION, run.options});
}

LinkLog::~LinkLog() = default;

std::int64_t LinkLog::run_id() const { return impl_->run; }
int LinkLog::written() const { return impl_->written; }

storage::LinkOutcome link_outcome(controller::navigation::ChangeReason reason) {
  switch (reason) {
    case controller::navigation::ChangeReason::kSuccess: return storage::LinkOutcome::kSuccess;
    case controller::navigation::ChangeReason::kFailure: return storage::LinkOutcome::kFailure;
    case controller::navigation::ChangeReason::kRecovery: return storage::LinkOutcome::kRecovery;
  }
  return storage::LinkOutcome::kRecovery;
}

void record_confidence_change(storage::Database& db, std::int64_t run, const core::LinkConfidenceChanged& c,
                              const core::Controller& ctl) {
  const auto& m = ctl.map();
  storage::NetworkStore(db).apply_outcome(run, static_cast<std::int64_t>(ctl.snapshot().ticks),
                                          std::string(m.place(c.from).name.view()),
                                          std::string(m.place(c.to).name.view()), link_outcome(c.reason), c.after);
}

void LinkLog::on_event(const core::Event& e, const core::Controller& ctl) {
  const auto* c = e.get<core::LinkConfidenceChanged>();
  if (!c) return;
  record_confidence_change(impl_->db, impl_->run, *c, ctl);
  ++impl_->written;
}

std::string links_report(const std::string& db_path, bool history) {
  if (!std::filesystem::exists(db_path)) throw std::runtime_error(db_path + ": no such file");
  storage::Database db(db_path, storage::OpenMode::kReadOnly);
  storage::NetworkStore net(db);
  std::string out;
  Table t({"from", "to", "confidence", "successes", "failures", "last outcome", "last run"});
  std::vector<storage::LinkRecord> links = net.read_links();
  SQLite::Statement q(db.sql(), "SELECT from_place, to_place, COALESCE(last_outcome, '-'), COALESCE(last_run, 0) FROM link_confidence");
  while (q.executeStep())
    for (const storage::LinkRecord& l : links)
      if (l.from == q.getColumn(0).getString() && l.to == q.getColumn(1).getString())
        t.row({l.from, l.to, fixed(l.confidence, 3), std::to_string(l.successes), std::to_string(l.failures),
               q.getColumn(2).getString(), q.getColumn(3).getInt64() == 0 ? "-" : std::to_string(q.getColumn(3).getInt64())});
  out += t.render();
  if (!history) return out;
  Table h({"run", "tick", "from", "to", "outcome", "before", "after"});
  for (const storage::LinkRecord& l : links)
    for (const storage::LinkEvent& e : net.history(l.from, l.to))
      h.row({std::to_string(e.run_id), std::to_string(e.tick), e.from, e.to, storage::to_string(e.outcome),
             fixed(e.before, 3), fixed(e.after, 3)});
  out += "\nhistory (per link, oldest first):\n" + h.render();
  return out;
}

}  // namespace magellan::host

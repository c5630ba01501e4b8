#include "storage/network_store.hpp"

#include <SQLiteCpp/Statement.h>
#include <cmath>

namespace magellan::storage {

namespace {

std::string link_name(const std::string& from, const std::string& to) {
  return "link '" + from + "' -> '" + to + "'";
}

void check_confidence(Database& db, const std::string& who, double c) {
  if (!(c > 0.0 && c <= 1.0))
    db.fail(who + ": confidence " + std::to_string(c) + " is outside (0, 1]");
}

// The FROM clause of queries over links with their from (a) and to (b) places, so the
// place names can be selected and matched.
constexpr const char* kLinkJoin =
    " FROM links l JOIN places a ON a.id = l.from_place JOIN places b ON b.id = l.to_place ";

}  // namespace

const char* to_string(LinkOutcome outcome) {
  switch (outcome) {
    case LinkOutcome::kSuccess: return "success";
    case LinkOutcome::kFailure: return "failure";
    case LinkOutcome::kRecovery: return "recovery";
  }
  return "?";
}

std::int64_t NetworkStore::place_id(const std::string& name) {
  const std::int64_t id = db_.guarded("cannot read the places", [&] {
    SQLite::Statement q(db_.sql(), "SELECT id FROM places WHERE name = ?");
    q.bind(1, name);
    return q.executeStep() ? q.getColumn(0).getInt64() : std::int64_t{0};
  });
  if (id == 0) db_.fail("no place named '" + name + "'");
  return id;
}

void NetworkStore::upsert_link(const LinkRecord& link) {
  const std::string who = link_name(link.from, link.to);
  check_confidence(db_, who, link.confidence);
  if (link.successes < 0 || link.failures < 0) db_.fail(who + ": counts must not be negative");
  if (link.from == link.to) db_.fail(who + ": a link must join two different places");
  Atomic atomic(db_);
  const std::int64_t from = place_id(link.from), to = place_id(link.to);
  db_.guarded("cannot write " + who, [&] {
    SQLite::Statement q(db_.sql(),
                        "INSERT INTO links (from_place, to_place, confidence, successes, failures) "
                        "VALUES (?, ?, ?, ?, ?) ON CONFLICT (from_place, to_place) DO UPDATE SET "
                        "confidence = excluded.confidence, successes = excluded.successes, "
                        "failures = excluded.failures");
    q.bind(1, from);
    q.bind(2, to);
    q.bind(3, link.confidence);
    q.bind(4, link.successes);
    q.bind(5, link.failures);
    q.exec();
  });
  atomic.release();
}

std::optional<LinkRecord> NetworkStore::read_link(const std::string& from, const std::string& to) {
  return db_.guarded("cannot read " + link_name(from, to), [&]() -> std::optional<LinkRecord> {
    SQLite::Statement q(db_.sql(), std::string("SELECT l.confidence, l.successes, l.failures") +
                                       kLinkJoin + "WHERE a.name = ?1 AND b.name = ?2");
    q.bind(1, from);
    q.bind(2, to);
    if (!q.executeStep()) return std::nullopt;
    return LinkRecord{from, to, q.getColumn(0).getDouble(), q.getColumn(1).getInt(),
                      q.getColumn(2).getInt()};
  });
}

std::vector<LinkRecord> NetworkStore::read_links() {
  return db_.guarded("cannot read the links", [&] {
    std::vector<LinkRecord> out;
    SQLite::Statement q(db_.sql(),
                        std::string("SELECT a.name, b.name, l.confidence, l.successes, l.failures") +
                            kLinkJoin + "ORDER BY a.name, b.name");
    while (q.executeStep())
      out.push_back({q.getColumn(0).getString(), q.getColumn(1).getString(),
                     q.getColumn(2).getDouble(), q.getColumn(3).getInt(), q.getColumn(4).getInt()});
    return out;
  });
}

bool NetworkStore::remove_link(const std::string& from, const std::string& to) {
  return db_.guarded("cannot remove " + link_name(from, to), [&] {
    SQLite::Statement q(db_.sql(),
                        "DELETE FROM links WHERE from_place = (SELECT id FROM places WHERE name = ?1) "
                        "AND to_place = (SELECT id FROM places WHERE name = ?2)");
    q.bind(1, from);
    q.bind(2, to);
    return q.exec() > 0;
  });
}

LinkEvent NetworkStore::apply_outcome(std::int64_t run_id, std::int64_t tick,
                                      const std::string& from, const std::string& to,
                                      LinkOutcome outcome, double confidence_after) {
  const std::string who = link_name(from, to);
  check_confidence(db_, who, confidence_after);
  if (tick < 0) db_.fail(who + ": tick " + std::to_string(tick) + " is negative");
  Atomic atomic(db_);
  LinkEvent e{run_id, tick, from, to, outcome, 0.0, confidence_after};
  db_.guarded("cannot record an outcome of " + who, [&] {
    SQLite::Statement find(db_.sql(), std::string("SELECT l.id, l.confidence") + kLinkJoin +
                                          "WHERE a.name = ?1 AND b.name = ?2");
    find.bind(1, from);
    find.bind(2, to);
    if (!find.executeStep()) db_.fail("no " + who);
    const std::int64_t link = find.getColumn(0).getInt64();
    e.before = find.getColumn(1).getDouble();
    SQLite::Statement update(db_.sql(),
                             outcome == LinkOutcome::kSuccess
                                 ? "UPDATE links SET confidence = ?, successes = successes + 1 WHERE id = ?"
                             : outcome == LinkOutcome::kFailure
                                 ? "UPDATE links SET confidence = ?, failures = failures + 1 WHERE id = ?"
                                 : "UPDATE links SET confidence = ? WHERE id = ?");
    update.bind(1, confidence_after);
    update.bind(2, link);
    update.exec();
    SQLite::Statement insert(db_.sql(),
                             "INSERT INTO link_events (run_id, tick, link_id, outcome, "
                             "confidence_before, confidence_after) VALUES (?, ?, ?, ?, ?, ?)");
    if (run_id != 0)
      insert.bind(1, run_id);
    else
      insert.bind(1);
    insert.bind(2, tick);
    insert.bind(3, link);
    insert.bind(4, to_string(outcome));
    insert.bind(5, e.before);
    insert.bind(6, e.after);
    insert.exec();
  });
  atomic.release();
  return e;
}

std::vector<LinkEvent> NetworkStore::events(const char* where, std::int64_t key) {
  return db_.guarded("cannot read the link history", [&] {
    std::vector<LinkEvent> out;
    SQLite::Statement q(db_.sql(),
                        std::string("SELECT COALESCE(e.run_id, 0), e.tick, a.name, b.name, "
                                    "e.outcome, e.confidence_before, e.confidence_after "
                                    "FROM link_events e JOIN links l ON l.id = e.link_id "
                                    "JOIN places a ON a.id = l.from_place "
                                    "JOIN places b ON b.id = l.to_place WHERE ") +
                            where + " ORDER BY e.id");
    q.bind(1, key);
    while (q.executeStep())
      out.push_back({q.getColumn(0).getInt64(), q.getColumn(1).getInt64(),
                     q.getColumn(2).getString(), q.getColumn(3).getString(),
                     q.getColumn(4).getString() == "success"   ? LinkOutcome::kSuccess
                     : q.getColumn(4).getString() == "failure" ? LinkOutcome::kFailure
                                                               : LinkOutcome::kRecovery,
                     q.getColumn(5).getDouble(), q.getColumn(6).getDouble()});
    return out;
  });
}

std::vector<LinkEvent> NetworkStore::history(const std::string& from, const std::string& to) {
  const std::optional<std::int64_t> id = db_.guarded("cannot read " + link_name(from, to), [&] {
    SQLite::Statement q(db_.sql(), std::string("SELECT l.id") + kLinkJoin +
                                       "WHERE a.name = ?1 AND b.name = ?2");
    q.bind(1, from);
    q.bind(2, to);
    return q.executeStep() ? std::optional<std::int64_t>(q.getColumn(0).getInt64()) : std::nullopt;
  });
  if (!id) return {};
  return events("e.link_id = ?1", *id);
}

std::vector<LinkEvent> NetworkStore::run_history(std::int64_t run_id) {
  return events("COALESCE(e.run_id, 0) = ?1", run_id);
}

}  // namespace magellan::storage

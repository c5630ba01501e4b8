#include "storage/similarity_store.hpp"

#include <SQLiteCpp/Statement.h>

#include <cmath>
#include <map>

namespace magellan::storage {

namespace {

std::int64_t place_id(Database& db, const std::string& name) {
  const std::int64_t id = db.guarded("cannot read the places", [&] {
    SQLite::Statement q(db.sql(), "SELECT id FROM places WHERE name = ?");
    q.bind(1, name);
    return q.executeStep() ? q.getColumn(0).getInt64() : std::int64_t{0};
  });
  if (id == 0) db.fail("no place named '" + name + "'");
  return id;
}

void check(Database& db, const SimilarityRecord& r) {
  const std::string who = "similarity of place '" + r.place + "' to '" + r.other + "'";
  if (r.place == r.other) db.fail(who + ": a place is not compared with itself");
  if (!(r.self_score > 0 && r.score >= 0 && r.score <= r.self_score && r.known >= 0 && r.known <= r.self_score))
    db.fail(who + ": scores out of range (score " + std::to_string(r.score) + ", self " +
            std::to_string(r.self_score) + ", known " + std::to_string(r.known) + ")");
  if (!std::isfinite(r.transform.x) || !std::isfinite(r.transform.y) || !(std::abs(r.transform.theta) <= hal::kPi))
    db.fail(who + ": the transform is not a finite pose");
}

}  // namespace

void SimilarityStore::write(const PlaceSimilarity& s) {
  for (const SimilarityRecord& r : s.similar) {
    if (r.place != s.place) db_.fail("similarity rows of place '" + s.place + "' name '" + r.place + "'");
    check(db_, r);
  }
  Atomic atomic(db_);
  const std::int64_t place = place_id(db_, s.place);
  std::vector<std::int64_t> others;
  for (const SimilarityRecord& r : s.similar) others.push_back(place_id(db_, r.other));
  db_.guarded("cannot write the similarity of place '" + s.place + "'", [&] {
    SQLite::Statement del(db_.sql(), "DELETE FROM place_similarity WHERE place_id = ?");
    del.bind(1, place);
    del.exec();
    SQLite::Statement done(db_.sql(), s.complete ? "INSERT OR IGNORE INTO place_similarity_complete (place_id) VALUES (?)"
                                                 : "DELETE FROM place_similarity_complete WHERE place_id = ?");
    done.bind(1, place);
    done.exec();
    for (std::size_t i = 0; i < s.similar.size(); ++i) {
      const SimilarityRecord& r = s.similar[i];
      SQLite::Statement q(db_.sql(),
                          "INSERT INTO place_similarity (place_id, other_id, rank, score, self_score, "
                          "known, x_m, y_m, theta_rad) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
      q.bind(1, place);
      q.bind(2, others[i]);
      q.bind(3, static_cast<std::int64_t>(i));
      q.bind(4, r.score);
      q.bind(5, r.self_score);
      q.bind(6, r.known);
      q.bind(7, r.transform.x);
      q.bind(8, r.transform.y);
      q.bind(9, r.transform.theta);
      q.exec();
    }
  });
  atomic.release();
}

std::vector<PlaceSimilarity> SimilarityStore::read_all() {
  std::map<std::string, PlaceSimilarity> by_place;
  db_.guarded("cannot read the place similarity", [&] {
    SQLite::Statement done(db_.sql(),
                           "SELECT p.name FROM place_similarity_complete c JOIN places p ON p.id = c.place_id");
    while (done.executeStep()) {
      PlaceSimilarity& s = by_place[done.getColumn(0).getString()];
      s.place = done.getColumn(0).getString();
      s.complete = true;
    }
    SQLite::Statement q(db_.sql(),
                        "SELECT p.name, o.name, s.score, s.self_score, s.known, s.x_m, s.y_m, s.theta_rad "
                        "FROM place_similarity s JOIN places p ON p.id = s.place_id "
                        "JOIN places o ON o.id = s.other_id ORDER BY p.name, s.rank");
    while (q.executeStep()) {
      SimilarityRecord r{q.getColumn(0).getString(), q.getColumn(1).getString(), q.getColumn(2).getInt(),
                         q.getColumn(3).getInt(), q.getColumn(4).getInt(),
                         {q.getColumn(5).getDouble(), q.getColumn(6).getDouble(), q.getColumn(7).getDouble()}};
      PlaceSimilarity& s = by_place[r.place];
      s.place = r.place;
      s.similar.push_back(std::move(r));
    }
  });
  std::vector<PlaceSimilarity> out;
  for (auto& [name, s] : by_place) out.push_back(std::move(s));
  return out;
}

}  // namespace magellan::storage

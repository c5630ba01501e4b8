#include "storage/migrations.hpp"

#include <SQLiteCpp/Database.h>
#include <string>

#include "controller/base/fixed_string.hpp"
#include "storage/database_file.hpp"
#include "storage/records.hpp"
#include "storage/row_checksum.hpp"

namespace magellan::storage {

static_assert(kMaxNameLength == controller::base::Name::kMaxLength,
              "the schema's name CHECKs must match the controller's inline names");

namespace {

// Version 1 (docs/storage.md). STRICT tables: a value of the wrong type is an error, not
// a silent conversion. Names are limited to what the controller's inline names hold (39).
// Poses are metres and radians with theta in [-pi, pi].
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE grids (
  id               INTEGER PRIMARY KEY,
  kind             TEXT    NOT NULL CHECK (kind IN ('room', 'place', 'recognition', 'short_term')),
  width            INTEGER NOT NULL CHECK (width BETWEEN 1 AND 4096),
  height           INTEGER NOT NULL CHECK (height BETWEEN 1 AND 4096),
  resolution_m     REAL    NOT NULL CHECK (resolution_m > 0),
  origin_x_m       REAL    NOT NULL,
  origin_y_m       REAL    NOT NULL,
  origin_theta_rad REAL    NOT NULL CHECK (origin_theta_rad BETWEEN -3.14159265358979324 AND 3.14159265358979324),
  prior            REAL    NOT NULL CHECK (prior > 0 AND prior < 1),
  encoding         TEXT    NOT NULL CHECK (encoding IN ('raw', 'rle')),
  version          INTEGER NOT NULL CHECK (version >= 1),
  data             BLOB    NOT NULL,
  checksum         INTEGER NOT NULL  -- FNV-1a 64 of data, as a signed 64-bit integer
) STRICT;

CREATE TABLE rooms (
  id      INTEGER PRIMARY KEY,
  name    TEXT    NOT NULL UNIQUE CHECK (length(name) BETWEEN 1 AND 39),
  grid_id INTEGER NOT NULL UNIQUE REFERENCES grids (id),
  frame   TEXT    NOT NULL CHECK (length(frame) >= 1)
) STRICT;

CREATE TABLE room_transforms (
  from_room INTEGER NOT NULL REFERENCES rooms (id) ON DELETE CASCADE,
  to_room   INTEGER NOT NULL REFERENCES rooms (id) ON DELETE CASCADE,
  x_m       REAL    NOT NULL,
  y_m       REAL    NOT NULL,
  theta_rad REAL    NOT NULL CHECK (theta_rad BETWEEN -3.14159265358979324 AND 3.14159265358979324),
  PRIMARY KEY (from_room, to_room),
  CHECK (from_room <> to_room)
) STRICT;

CREATE TABLE places (
  id        INTEGER PRIMARY KEY,
  name      TEXT    NOT NULL UNIQUE CHECK (length(name) BETWEEN 1 AND 39),
  room_id   INTEGER NOT NULL REFERENCES rooms (id),
  x_m       REAL    NOT NULL,
  y_m       REAL    NOT NULL,
  theta_rad REAL    NOT NULL CHECK (theta_rad BETWEEN -3.14159265358979324 AND 3.14159265358979324),
  grid_id   INTEGER NOT NULL UNIQUE REFERENCES grids (id)
) STRICT;
CREATE INDEX places_room ON places (room_id);

-- One row per directed pair: the network is a set of directed links.
CREATE TABLE links (
  id         INTEGER PRIMARY KEY,
  from_place INTEGER NOT NULL REFERENCES places (id) ON DELETE CASCADE,
  to_place   INTEGER NOT NULL REFERENCES places (id) ON DELETE CASCADE,
  confidence REAL    NOT NULL CHECK (confidence > 0 AND confidence <= 1),
  successes  INTEGER NOT NULL DEFAULT 0 CHECK (successes >= 0),
  failures   INTEGER NOT NULL DEFAULT 0 CHECK (failures >= 0),
  UNIQUE (from_place, to_place),
  CHECK (from_place <> to_place)
) STRICT;
CREATE INDEX links_to ON links (to_place);

CREATE TABLE runs (
  id              INTEGER PRIMARY KEY,
  started_at      TEXT    NOT NULL CHECK (length(started_at) >= 1),  -- ISO-8601, from the host
  world           TEXT    NOT NULL,
  seed            INTEGER NOT NULL,  -- the unsigned 64-bit seed, bit for bit
  program_version TEXT    NOT NULL,
  options         TEXT    NOT NULL
) STRICT;

-- The history of every confidence change; run_id is NULL outside a recorded run.
CREATE TABLE link_events (
  id                INTEGER PRIMARY KEY,
  run_id            INTEGER REFERENCES runs (id) ON DELETE SET NULL,
  tick              INTEGER NOT NULL CHECK (tick >= 0),
  link_id           INTEGER NOT NULL REFERENCES links (id) ON DELETE CASCADE,
  outcome           TEXT    NOT NULL CHECK (outcome IN ('success', 'failure')),
  confidence_before REAL    NOT NULL CHECK (confidence_before > 0 AND confidence_before <= 1),
  confidence_after  REAL    NOT NULL CHECK (confidence_after > 0 AND confidence_after <= 1)
) STRICT;
CREATE INDEX link_events_link ON link_events (link_id, id);
CREATE INDEX link_events_run ON link_events (run_id);

CREATE TABLE recognition_results (
  id        INTEGER PRIMARY KEY,
  run_id    INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  tick      INTEGER NOT NULL CHECK (tick >= 0),
  place_id  INTEGER REFERENCES places (id) ON DELETE SET NULL,  -- NULL: no place found
  x_m       REAL    NOT NULL,
  y_m       REAL    NOT NULL,
  theta_rad REAL    NOT NULL,
  score     REAL    NOT NULL,
  runner_up REAL    NOT NULL,
  margin    REAL    NOT NULL,
  outcome   TEXT    NOT NULL CHECK (outcome IN ('recognized', 'ambiguous', 'not_recognized'))
) STRICT;
CREATE INDEX recognition_results_run ON recognition_results (run_id, tick);

-- Views for people reading the file with sqlite3: names, not ids.
CREATE VIEW link_confidence AS
SELECT pf.name AS from_place, pt.name AS to_place, l.confidence, l.successes, l.failures,
       e.outcome AS last_outcome, r.started_at AS last_run_started_at, e.run_id AS last_run,
       e.tick AS last_tick
FROM links l
JOIN places pf ON pf.id = l.from_place
JOIN places pt ON pt.id = l.to_place
LEFT JOIN link_events e ON e.id = (SELECT max(id) FROM link_events WHERE link_id = l.id)
LEFT JOIN runs r ON r.id = e.run_id
ORDER BY pf.name, pt.name;

CREATE VIEW places_by_room AS
SELECT r.name AS room, p.name AS place, p.x_m, p.y_m, p.theta_rad,
       round(p.theta_rad * 57.29577951308232, 2) AS theta_deg, p.grid_id
FROM places p JOIN rooms r ON r.id = p.room_id
ORDER BY r.name, p.name;

-- Who owns each grid; `magellan db check` names damaged grids through it.
CREATE VIEW grid_owners AS
SELECT g.id AS grid_id, g.kind, g.width, g.height, length(g.data) AS bytes,
       COALESCE((SELECT 'room ''' || name || '''' FROM rooms WHERE grid_id = g.id),
                (SELECT 'place ''' || name || '''' FROM places WHERE grid_id = g.id),
                'no owner') AS owner
FROM grids g
ORDER BY g.id;
)sql";

// Version 2. The map's generation: every change of a room, place, room transform or grid
// advances it (triggers, so no writer can forget), and a writer that loaded the map earlier
// (`localize --adapt on`) refuses to write back over a map that changed meanwhile. `teaching`
// is 1 while `teach` stores a new map grid by grid: such a map is not whole and is never used.
// Row checksums (storage/row_checksum.hpp) over every field of the map's rows other than the
// grid cells, which have their own: a flipped byte in a pose or transform is found by
// `db check`; the migration computes them for the rows already there.
constexpr const char* kSchemaV2 = R"sql(
CREATE TABLE map_state (
  id         INTEGER PRIMARY KEY CHECK (id = 1),
  generation INTEGER NOT NULL CHECK (generation >= 0),
  teaching   INTEGER NOT NULL CHECK (teaching IN (0, 1))
) STRICT;
INSERT INTO map_state (id, generation, teaching) VALUES (1, 0, 0);

CREATE TRIGGER rooms_insert AFTER INSERT ON rooms BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER rooms_update AFTER UPDATE ON rooms BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER rooms_delete AFTER DELETE ON rooms BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER places_insert AFTER INSERT ON places BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER places_update AFTER UPDATE ON places BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER places_delete AFTER DELETE ON places BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER room_transforms_insert AFTER INSERT ON room_transforms BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER room_transforms_update AFTER UPDATE ON room_transforms BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER room_transforms_delete AFTER DELETE ON room_transforms BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER grids_insert AFTER INSERT ON grids BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER grids_update AFTER UPDATE ON grids BEGIN UPDATE map_state SET generation = generation + 1; END;
CREATE TRIGGER grids_delete AFTER DELETE ON grids BEGIN UPDATE map_state SET generation = generation + 1; END;

ALTER TABLE grids ADD COLUMN row_checksum INTEGER;
ALTER TABLE rooms ADD COLUMN row_checksum INTEGER;
ALTER TABLE places ADD COLUMN row_checksum INTEGER;
ALTER TABLE room_transforms ADD COLUMN row_checksum INTEGER;
)sql";

// Version 3: look-alike places (storage/similarity_store.hpp). For each place its most alike
// others, ranked; a place in place_similarity_complete has been compared with every other.
constexpr const char* kSchemaV3 = R"sql(
CREATE TABLE place_similarity (
  place_id   INTEGER NOT NULL REFERENCES places (id) ON DELETE CASCADE,
  other_id   INTEGER NOT NULL REFERENCES places (id) ON DELETE CASCADE,
  rank       INTEGER NOT NULL CHECK (rank >= 0),  -- 0: the most alike
  score      INTEGER NOT NULL CHECK (score >= 0),
  self_score INTEGER NOT NULL CHECK (self_score > 0 AND score <= self_score),
  known      INTEGER NOT NULL CHECK (known BETWEEN 0 AND self_score),
  x_m        REAL    NOT NULL,
  y_m        REAL    NOT NULL,
  theta_rad  REAL    NOT NULL CHECK (theta_rad BETWEEN -3.14159265358979324 AND 3.14159265358979324),
  PRIMARY KEY (place_id, other_id),
  UNIQUE (place_id, rank),
  CHECK (place_id <> other_id)
) STRICT;
CREATE INDEX place_similarity_other ON place_similarity (other_id);

CREATE TABLE place_similarity_complete (
  place_id INTEGER PRIMARY KEY REFERENCES places (id) ON DELETE CASCADE
) STRICT;

-- Distinctness: the share of the place's known cells that the other place's grid
-- contradicts or lacks at its best alignment (0: a twin).
CREATE VIEW place_similarity_by_name AS
SELECT p.name AS place, o.name AS other, s.rank,
       round(1.0 * (s.self_score - s.score) / max(s.known, 1), 3) AS distinctness,
       s.score, s.self_score, s.known
FROM place_similarity s
JOIN places p ON p.id = s.place_id
JOIN places o ON o.id = s.other_id
ORDER BY p.name, s.rank;
)sql";

// Version 4: adaptive navigation. A link's confidence also changes by recovery (a failed
// link coming back with time or with successes nearby, docs/navigation.md), recorded as
// outcome 'recovery' without counting a traversal. SQLite cannot change a CHECK in place:
// the table is rebuilt with its rows, indexes and the view that reads it.
constexpr const char* kSchemaV4 = R"sql(
DROP VIEW link_confidence;
CREATE TABLE link_events_v4 (
  id                INTEGER PRIMARY KEY,
  run_id            INTEGER REFERENCES runs (id) ON DELETE SET NULL,
  tick              INTEGER NOT NULL CHECK (tick >= 0),
  link_id           INTEGER NOT NULL REFERENCES links (id) ON DELETE CASCADE,
  outcome           TEXT    NOT NULL CHECK (outcome IN ('success', 'failure', 'recovery')),
  confidence_before REAL    NOT NULL CHECK (confidence_before > 0 AND confidence_before <= 1),
  confidence_after  REAL    NOT NULL CHECK (confidence_after > 0 AND confidence_after <= 1)
) STRICT;
INSERT INTO link_events_v4 SELECT id, run_id, tick, link_id, outcome, confidence_before, confidence_after FROM link_events;
DROP TABLE link_events;
ALTER TABLE link_events_v4 RENAME TO link_events;
CREATE INDEX link_events_link ON link_events (link_id, id);
CREATE INDEX link_events_run ON link_events (run_id);
CREATE VIEW link_confidence AS
SELECT pf.name AS from_place, pt.name AS to_place, l.confidence, l.successes, l.failures,
       e.outcome AS last_outcome, r.started_at AS last_run_started_at, e.run_id AS last_run,
       e.tick AS last_tick
FROM links l
JOIN places pf ON pf.id = l.from_place
JOIN places pt ON pt.id = l.to_place
LEFT JOIN link_events e ON e.id = (SELECT max(id) FROM link_events WHERE link_id = l.id)
LEFT JOIN runs r ON r.id = e.run_id
ORDER BY pf.name, pt.name;
)sql";

}  // namespace

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> list = {
      {"rooms, room transforms, grids, places, links, link events, runs, recognition results",
       kSchemaV1},
      {"map generation, unfinished teaching, row checksums of grids, rooms, places and transforms",
       kSchemaV2, fill_row_checksums},
      {"look-alike places: place_similarity, place_similarity_complete", kSchemaV3},
      {"link recovery: link_events outcome 'recovery'", kSchemaV4},
  };
  return list;
}

int latest_schema_version() { return static_cast<int>(migrations().size()); }

void apply_migrations(SQLite::Database& db, int from_version) {
  const auto& list = migrations();
  for (std::size_t v = static_cast<std::size_t>(from_version); v < list.size(); ++v) {
    db.exec(list[v].sql);
    if (list[v].after) list[v].after(db);
  }
  // PRAGMA takes no bound parameters; both values are integers we format ourselves.
  db.exec("PRAGMA user_version = " + std::to_string(list.size()));
  db.exec("PRAGMA application_id = " + std::to_string(static_cast<std::int32_t>(kApplicationId)));
}

}  // namespace magellan::storage

// The schema and its migrations. The version lives in PRAGMA user_version; migration N takes
// a database from version N to N+1; all that are due run in one exclusive transaction. Never
// edit a published migration: add the next one.
#include <array>

#include "draftlab/store/store.hpp"
#include "sqlite.hpp"

namespace draftlab::store::detail {

namespace {

// Version 0 -> 1: sessions, runs, readings, events, raw bytes.
constexpr const char* kMigration1 = R"sql(
CREATE TABLE sessions (
  id INTEGER PRIMARY KEY,
  started_at_s REAL NOT NULL,
  source TEXT NOT NULL,
  note TEXT NOT NULL DEFAULT '',
  fingerprint TEXT NOT NULL DEFAULT ''
);
CREATE INDEX sessions_fingerprint ON sessions(fingerprint);
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  kind TEXT NOT NULL CHECK (kind IN ('run', 'rolling')),
  block INTEGER,
  speed_kph REAL,
  rake_deg REAL,
  depth_cm REAL,
  width_cm REAL NOT NULL CHECK (width_cm > 0),
  replicate INTEGER NOT NULL DEFAULT 1,
  started_at_s REAL NOT NULL,
  ended_at_s REAL,
  note TEXT NOT NULL DEFAULT '',
  format TEXT NOT NULL,
  source TEXT NOT NULL DEFAULT ''
);
CREATE TABLE readings (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  sequence INTEGER NOT NULL,
  received_at_s REAL NOT NULL,
  kN REAL NOT NULL,
  mode TEXT NOT NULL CHECK (mode IN ('gross', 'net')),
  raw TEXT NOT NULL,
  PRIMARY KEY (run_id, sequence)
) WITHOUT ROWID;
CREATE TABLE events (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id),
  at_s REAL NOT NULL,
  kind TEXT NOT NULL,
  reason TEXT NOT NULL DEFAULT '',
  detail TEXT NOT NULL DEFAULT '',
  raw BLOB
);
CREATE INDEX events_run ON events(run_id);
CREATE TABLE raw_chunks (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  offset INTEGER NOT NULL,
  received_at_s REAL NOT NULL,
  bytes BLOB NOT NULL,
  PRIMARY KEY (run_id, offset)
) WITHOUT ROWID;
CREATE TRIGGER readings_immutable_u BEFORE UPDATE ON readings BEGIN SELECT RAISE(ABORT, 'readings are never changed'); END;
CREATE TRIGGER readings_immutable_d BEFORE DELETE ON readings BEGIN SELECT RAISE(ABORT, 'readings are never deleted'); END;
CREATE TRIGGER events_immutable_u BEFORE UPDATE ON events BEGIN SELECT RAISE(ABORT, 'events are never changed'); END;
CREATE TRIGGER events_immutable_d BEFORE DELETE ON events BEGIN SELECT RAISE(ABORT, 'events are never deleted'); END;
CREATE TRIGGER raw_immutable_u BEFORE UPDATE ON raw_chunks BEGIN SELECT RAISE(ABORT, 'raw bytes are never changed'); END;
CREATE TRIGGER raw_immutable_d BEFORE DELETE ON raw_chunks BEGIN SELECT RAISE(ABORT, 'raw bytes are never deleted'); END;
CREATE TRIGGER sessions_immutable_u BEFORE UPDATE ON sessions BEGIN SELECT RAISE(ABORT, 'sessions are never changed'); END;
CREATE TRIGGER sessions_immutable_d BEFORE DELETE ON sessions BEGIN SELECT RAISE(ABORT, 'sessions are never deleted'); END;
CREATE TRIGGER runs_immutable_d BEFORE DELETE ON runs BEGIN SELECT RAISE(ABORT, 'runs are never deleted'); END;
CREATE TRIGGER runs_closed_v1 BEFORE UPDATE ON runs WHEN OLD.ended_at_s IS NOT NULL
BEGIN SELECT RAISE(ABORT, 'an ended run is never changed'); END;
)sql";

// Version 1 -> 2: extra named values per run (carried to the measured dataset) and the edit
// log; an ended run may now change, but only together with a logged edit of that run.
constexpr const char* kMigration2 = R"sql(
CREATE TABLE run_extras (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY (run_id, name)
) WITHOUT ROWID;
CREATE TRIGGER extras_immutable_u BEFORE UPDATE ON run_extras BEGIN SELECT RAISE(ABORT, 'extras are never changed'); END;
CREATE TRIGGER extras_immutable_d BEFORE DELETE ON run_extras BEGIN SELECT RAISE(ABORT, 'extras are never deleted'); END;
CREATE TABLE edits (
  id INTEGER PRIMARY KEY,
  at_s REAL NOT NULL,
  run_id INTEGER NOT NULL REFERENCES runs(id),
  field TEXT NOT NULL,
  old_value TEXT,
  new_value TEXT,
  reason TEXT NOT NULL CHECK (length(reason) > 0)
);
CREATE TRIGGER edits_immutable_u BEFORE UPDATE ON edits BEGIN SELECT RAISE(ABORT, 'edits are never changed'); END;
CREATE TRIGGER edits_immutable_d BEFORE DELETE ON edits BEGIN SELECT RAISE(ABORT, 'edits are never deleted'); END;
ALTER TABLE runs ADD COLUMN last_edit_id INTEGER REFERENCES edits(id);
DROP TRIGGER runs_closed_v1;
CREATE TRIGGER runs_closed_changes_by_edit BEFORE UPDATE ON runs
WHEN OLD.ended_at_s IS NOT NULL AND (NEW.last_edit_id IS OLD.last_edit_id OR NOT EXISTS (
  SELECT 1 FROM edits WHERE id = NEW.last_edit_id AND run_id = OLD.id))
BEGIN SELECT RAISE(ABORT, 'an ended run changes only through a logged edit'); END;
)sql";

// Version 2 -> 3: events carry how many readings they concern and for how long (a frozen
// stretch drops N stale readings over D seconds; a dropout lasts D seconds).
constexpr const char* kMigration3 = R"sql(
ALTER TABLE events ADD COLUMN count INTEGER NOT NULL DEFAULT 0;
ALTER TABLE events ADD COLUMN duration_s REAL NOT NULL DEFAULT 0;
)sql";

// Version 3 -> 4: a run may be excluded (redone, skipped, a stone hit) with a reason; it keeps
// every reading, and the summaries leave it out unless asked. Existing runs stay included.
constexpr const char* kMigration4 = R"sql(
ALTER TABLE runs ADD COLUMN excluded INTEGER NOT NULL DEFAULT 0 CHECK (excluded IN (0, 1));
ALTER TABLE runs ADD COLUMN excluded_reason TEXT NOT NULL DEFAULT '';
)sql";

constexpr std::array<const char*, kSchemaVersion> kMigrations = {kMigration1, kMigration2, kMigration3,
                                                                 kMigration4};

}  // namespace

int user_version(sqlite3* db) {
  Statement s(db, "PRAGMA user_version");
  s.step();
  return static_cast<int>(s.integer(0));
}

int migrate(sqlite3* db, int target_version) {
  // The version is read inside the write transaction: read before it, two starts on a new
  // store would both see 0 and the second would fail on "table sessions already exists".
  exec(db, "BEGIN EXCLUSIVE");
  try {
    const int found = user_version(db);
    if (found > kSchemaVersion)
      throw std::runtime_error("the database has schema version " + std::to_string(found) +
                               ", newer than this draftlab (" + std::to_string(kSchemaVersion) + ")");
    for (int v = found; v < target_version; ++v) {
      exec(db, kMigrations[static_cast<std::size_t>(v)]);
      exec(db, "PRAGMA user_version = " + std::to_string(v + 1));
    }
    exec(db, "COMMIT");
    return found;
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace draftlab::store::detail

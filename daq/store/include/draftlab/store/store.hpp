#pragma once
// The measurement store: one SQLite file per campaign. Sessions hold runs; runs hold
// readings, events (rejected lines, dropouts, frozen values, reconnects) and the raw bytes of
// their stream, so every run can be replayed through the parser again.
//
// Durability: WAL journal, synchronous=FULL, one writer. Writes go into a transaction that
// opens at the first write and closes at commit(): the caller chooses the batching (a live
// logger commits at most every 250 ms; replay commits once, so a failed replay leaves the
// database as it was).
//
// One writer: a writer (open, open_existing) holds an flock on PATH.lock, which names it (pid,
// host, command, since); a second writer is refused with StoreLocked (exit 2) instead of dying
// on SQLite's busy timeout mid-run. Readers (open_read_only) take no lock and never write, so
// they work beside a logger and on read-only media.
//
// Immutability: readings, events, raw bytes and sessions are never updated or deleted, and a
// run, once ended, changes only through edit_run(), which logs old and new value and reason
// (enforced by triggers in the schema, not only by this class).
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draftlab/core/error.hpp"

namespace draftlab::store {

inline constexpr int kSchemaVersion = 4;

using Id = std::int64_t;

// The treatment of a run as logged. A rolling run (tine lifted) has no treatment fields.
struct RunInfo {
  std::string kind = "run";  // "run" or "rolling"
  std::optional<int> block;
  std::optional<double> speed_kph;
  std::optional<double> rake_deg;
  std::optional<double> depth_cm;
  double width_cm = 5.0;
  int replicate = 1;
  double started_at_s = 0.0;  // epoch seconds, UTC
  std::string note;
  std::string format = "string1";  // the line format its stream was parsed with
  std::string source;              // capture file, port, ...
  // Further named values carried to the measured dataset (attained_depth_cm, run_order, ...).
  std::vector<std::pair<std::string, std::string>> extras;
};

struct RunRecord {
  Id id = 0;
  Id session_id = 0;
  RunInfo info;
  std::optional<double> ended_at_s;
  // Left out of summaries and exports unless asked (redone, skipped, or set by an edit); its
  // readings stay stored.
  bool excluded = false;
  std::string excluded_reason;
};

struct SessionRecord {
  Id id = 0;
  double started_at_s = 0.0;
  std::string source;
  std::string note;
  std::string fingerprint;
};

struct ReadingRow {
  std::int64_t sequence = 0;  // 1-based within the run
  double received_at_s = 0.0;
  double kN = 0.0;
  std::string mode;  // "gross" / "net"
  std::string raw;
};

struct EventRow {
  Id id = 0;
  Id run_id = 0;
  double at_s = 0.0;
  std::string kind;    // "rejected", "dropout", "frozen", "reconnect"
  std::string reason;  // for rejected lines: the parser's reason
  std::string detail;
  std::string raw;
  std::int64_t count = 0;   // readings concerned (frozen: stale readings dropped)
  double duration_s = 0.0;  // dropout and frozen: how long
};

struct RawChunk {
  std::int64_t offset = 0;  // bytes of the run's stream before this chunk
  double received_at_s = 0.0;
  std::string bytes;
};

struct EditRecord {
  Id id = 0;
  double at_s = 0.0;
  Id run_id = 0;
  std::string field;
  std::string old_value;
  std::string new_value;
  std::string reason;
};

// Another writer holds the store (its lock file names who). A user's matter: exit 2.
class StoreLocked : public InputError {
 public:
  using InputError::InputError;
};

// The file at path() is no longer the one this connection writes (its folder deleted, the file
// moved or replaced): what is committed lives only in the open connection until rescue().
class StoreLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes held in memory while the disk refuses them (hold_writes_when_full).
struct Outage {
  double since_s = 0.0;  // epoch seconds of the first failed write
  std::string why;       // "disk full", or "write error: ..." (SQLITE_IOERR, e.g. a quota)
  std::size_t held_writes = 0;
  std::size_t held_readings = 0;
};

class Store {
 public:
  // A writer: opens (creating if absent), takes the writer lock and migrates to kSchemaVersion
  // (in one exclusive transaction, so two starts on a new store cannot race). Throws
  // StoreLocked, InputError (not a SQLite file, a folder that cannot be written), runtime_error.
  static Store open(const std::string& path);
  // A writer of an existing store; InputError if it is absent or not a draftlab store.
  static Store open_existing(const std::string& path);
  // A reader: never writes, takes no lock, works beside a writer and on a read-only file or
  // folder. An older schema is upgraded first when the store can be written, else InputError.
  static Store open_read_only(const std::string& path);
  // Creates a store at an older schema version, to test the migrations.
  static Store create_at_version(const std::string& path, int schema_version);
  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();  // commits pending writes

  int schema_version() const;
  const std::string& path() const;
  bool read_only() const;

  Id begin_session(const std::string& source, const std::string& note, double started_at_s,
                   const std::string& fingerprint = "");
  Id begin_run(Id session, const RunInfo& info);
  // Returns the reading's sequence number within the run.
  std::int64_t append_reading(Id run, double received_at_s, double kN, const std::string& mode,
                              const std::string& raw);
  Id append_event(Id run, double at_s, const std::string& kind, const std::string& reason,
                  const std::string& detail, const std::string& raw = "", std::int64_t count = 0,
                  double duration_s = 0.0);
  void append_raw(Id run, double received_at_s, const std::string& bytes);
  void end_run(Id run, double ended_at_s);

  // Makes the writes durable. Throws StoreLost when the file at path() is no longer this one
  // (checked at every call, also with nothing to commit), runtime_error on a failure.
  void commit();
  // As commit(), but a write the disk refuses (SQLITE_FULL, SQLITE_IOERR) is not an error: with
  // hold_writes_when_full the writes stay in memory, in order, and false is returned; each later
  // call retries them first.
  bool try_commit();
  void rollback();  // drops writes since the last commit
  std::size_t pending() const;  // writes since the last commit
  // Keep every write since the last commit in memory so a full disk loses nothing (the live
  // logger; replay leaves it off and fails whole instead).
  void hold_writes_when_full(bool on);
  std::optional<Outage> outage() const;
  // Why the file at path() is not the one open (deleted, moved or replaced), if it is not.
  std::optional<std::string> lost() const;
  // Writes everything this connection holds (committed, and held through a full disk) as a
  // complete store to a new file STEM.rescued-UTC.db beside path(), else in the working folder,
  // else in $TMPDIR or /tmp; returns its path. Throws runtime_error naming every place tried.
  std::string rescue();

  // Changes one field of a run (note, block, speed_kph, rake_deg, depth_cm, width_cm,
  // replicate, kind, excluded) and logs it. Commits. InputError for an unknown run or field.
  // excluded takes yes/no (1/0); excluding stores the edit's reason as the run's
  // excluded_reason.
  Id edit_run(Id run, const std::string& field, const std::string& new_value, const std::string& reason,
              double at_s);

  // Marks a run excluded (or included again) through a logged edit; the reason is both the
  // edit's and the exclusion's. Commits.
  Id set_excluded(Id run, bool excluded, const std::string& reason, double at_s);

  std::vector<SessionRecord> sessions() const;
  std::optional<SessionRecord> session_with_fingerprint(const std::string& fingerprint) const;
  std::vector<RunRecord> runs() const;
  std::vector<ReadingRow> readings(Id run) const;
  std::vector<EventRow> events(Id run) const;
  std::vector<RawChunk> raw(Id run) const;
  std::vector<EditRecord> edits() const;

  struct Impl;  // opaque: the SQLite connection and prepared statements

 private:
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace draftlab::store

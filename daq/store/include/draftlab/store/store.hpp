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
// Immutability: readings, events, raw bytes and sessions are never updated or deleted, and a
// run, once ended, changes only through edit_run(), which logs old and new value and reason
// (enforced by triggers in the schema, not only by this class).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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

class Store {
 public:
  // Opens (creating if absent) and migrates to kSchemaVersion. Throws std::runtime_error.
  static Store open(const std::string& path);
  // Opens an existing store without creating or migrating it; InputError if it is absent.
  static Store open_existing(const std::string& path);
  // Creates a store at an older schema version, to test the migrations.
  static Store create_at_version(const std::string& path, int schema_version);
  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();  // commits pending writes

  int schema_version() const;
  const std::string& path() const;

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

  void commit();
  void rollback();  // drops writes since the last commit
  std::size_t pending() const;  // writes since the last commit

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

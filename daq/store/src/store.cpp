#include "draftlab/store/store.hpp"

#include <filesystem>
#include <map>

#include "draftlab/core/error.hpp"
#include "sqlite.hpp"

namespace draftlab::store {

namespace detail {

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw std::runtime_error(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

void exec(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    std::string m = message ? message : "unknown error";
    sqlite3_free(message);
    throw std::runtime_error("sqlite: " + m);
  }
}

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) fail(db, "prepare '" + sql + "'");
}

Statement& Statement::operator=(Statement&& o) noexcept {
  if (this != &o) {
    sqlite3_finalize(stmt_);
    db_ = o.db_;
    stmt_ = o.stmt_;
    o.stmt_ = nullptr;
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int i, std::int64_t v) {
  sqlite3_bind_int64(stmt_, i, v);
  return *this;
}
Statement& Statement::bind(int i, double v) {
  sqlite3_bind_double(stmt_, i, v);
  return *this;
}
Statement& Statement::bind(int i, const std::string& v) {
  sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::bind_blob(int i, const std::string& v) {
  sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::bind_null(int i) {
  sqlite3_bind_null(stmt_, i);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  std::string sql = sqlite3_sql(stmt_);
  sqlite3_reset(stmt_);
  fail(db_, "sqlite step '" + sql + "'");
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
std::int64_t Statement::integer(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::real(int col) const { return sqlite3_column_double(stmt_, col); }
std::string Statement::text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
}
std::string Statement::blob(int col) const {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
}

}  // namespace detail

using detail::exec;
using detail::Statement;

struct Store::Impl {
  std::string path;
  sqlite3* db = nullptr;
  bool in_transaction = false;
  std::size_t pending = 0;
  std::map<Id, std::int64_t> next_sequence;
  std::map<Id, std::int64_t> next_offset;
  Statement insert_reading, insert_event, insert_raw;

  ~Impl() {
    insert_reading = Statement();
    insert_event = Statement();
    insert_raw = Statement();
    if (db) sqlite3_close(db);
  }

  void write() {
    if (!in_transaction) {
      exec(db, "BEGIN IMMEDIATE");
      in_transaction = true;
    }
    ++pending;
  }

  // Statements of the append path, prepared once, at first use (a store created at an older
  // schema version for a migration test never uses them).
  Statement& reading_statement() {
    if (!insert_reading.prepared())
      insert_reading = Statement(db,
                                 "INSERT INTO readings(run_id, sequence, received_at_s, kN, mode, raw) "
                                 "VALUES (?, ?, ?, ?, ?, ?)");
    return insert_reading;
  }
  Statement& event_statement() {
    if (!insert_event.prepared())
      insert_event = Statement(db,
                               "INSERT INTO events(run_id, at_s, kind, reason, detail, raw, count, duration_s) "
                               "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    return insert_event;
  }
  Statement& raw_statement() {
    if (!insert_raw.prepared())
      insert_raw = Statement(db, "INSERT INTO raw_chunks(run_id, offset, received_at_s, bytes) VALUES (?, ?, ?, ?)");
    return insert_raw;
  }

  std::int64_t scalar(const std::string& sql, Id arg) {
    Statement s(db, sql);
    s.bind(1, arg);
    return s.step() && !s.is_null(0) ? s.integer(0) : 0;
  }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;

Store::~Store() {
  if (impl_ && impl_->in_transaction) {
    try {
      commit();
    } catch (...) {
      // A destructor cannot report; the transaction rolls back when the connection closes.
    }
  }
}

namespace {

std::unique_ptr<Store::Impl> connect(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string m = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open database " + path + ": " + m);
  }
  auto impl = std::make_unique<Store::Impl>();
  impl->path = path;
  impl->db = db;
  sqlite3_busy_timeout(db, 5000);
  exec(db, "PRAGMA journal_mode = WAL");
  exec(db, "PRAGMA synchronous = FULL");
  exec(db, "PRAGMA foreign_keys = ON");
  return impl;
}

}  // namespace

Store Store::open(const std::string& path) {
  auto impl = connect(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  detail::migrate(impl->db, kSchemaVersion);
  return Store(std::move(impl));
}

Store Store::create_at_version(const std::string& path, int schema_version) {
  auto impl = connect(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  detail::migrate(impl->db, schema_version);
  return Store(std::move(impl));
}

Store Store::open_existing(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError({path, std::nullopt, "--db"}, "no such database");
  auto impl = connect(path, SQLITE_OPEN_READWRITE);
  const int v = detail::user_version(impl->db);
  if (v == 0) throw InputError({path, std::nullopt, "--db"}, "not a draftlab database (no schema)");
  detail::migrate(impl->db, kSchemaVersion);
  return Store(std::move(impl));
}

int Store::schema_version() const { return detail::user_version(impl_->db); }
const std::string& Store::path() const { return impl_->path; }

Id Store::begin_session(const std::string& source, const std::string& note, double started_at_s,
                        const std::string& fingerprint) {
  impl_->write();
  Statement s(impl_->db, "INSERT INTO sessions(started_at_s, source, note, fingerprint) VALUES (?, ?, ?, ?)");
  s.bind(1, started_at_s).bind(2, source).bind(3, note).bind(4, fingerprint).run();
  return sqlite3_last_insert_rowid(impl_->db);
}

Id Store::begin_run(Id session, const RunInfo& info) {
  impl_->write();
  Statement s(impl_->db,
              "INSERT INTO runs(session_id, kind, block, speed_kph, rake_deg, depth_cm, width_cm, replicate, "
              "started_at_s, note, format, source) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, session).bind(2, info.kind).bind(3, info.block).bind(4, info.speed_kph).bind(5, info.rake_deg);
  s.bind(6, info.depth_cm).bind(7, info.width_cm).bind(8, info.replicate).bind(9, info.started_at_s);
  s.bind(10, info.note).bind(11, info.format).bind(12, info.source).run();
  const Id run = sqlite3_last_insert_rowid(impl_->db);
  if (!info.extras.empty()) {
    Statement x(impl_->db, "INSERT INTO run_extras(run_id, position, name, value) VALUES (?, ?, ?, ?)");
    int position = 0;
    for (const auto& [name, value] : info.extras) x.bind(1, run).bind(2, position++).bind(3, name).bind(4, value).run();
  }
  impl_->next_sequence[run] = 1;
  impl_->next_offset[run] = 0;
  return run;
}

std::int64_t Store::append_reading(Id run, double received_at_s, double kN, const std::string& mode,
                                   const std::string& raw) {
  auto it = impl_->next_sequence.find(run);
  if (it == impl_->next_sequence.end())
    it = impl_->next_sequence
             .emplace(run, impl_->scalar("SELECT MAX(sequence) FROM readings WHERE run_id = ?", run) + 1)
             .first;
  impl_->write();
  const std::int64_t sequence = it->second;
  auto& s = impl_->reading_statement();
  s.bind(1, run).bind(2, sequence).bind(3, received_at_s).bind(4, kN).bind(5, mode).bind(6, raw).run();
  ++it->second;
  return sequence;
}

Id Store::append_event(Id run, double at_s, const std::string& kind, const std::string& reason,
                       const std::string& detail, const std::string& raw, std::int64_t count,
                       double duration_s) {
  impl_->write();
  auto& s = impl_->event_statement();
  s.bind(1, run).bind(2, at_s).bind(3, kind).bind(4, reason).bind(5, detail);
  if (raw.empty())
    s.bind_null(6);
  else
    s.bind_blob(6, raw);
  s.bind(7, count).bind(8, duration_s).run();
  return sqlite3_last_insert_rowid(impl_->db);
}

void Store::append_raw(Id run, double received_at_s, const std::string& bytes) {
  if (bytes.empty()) return;
  auto it = impl_->next_offset.find(run);
  if (it == impl_->next_offset.end())
    it = impl_->next_offset
             .emplace(run, impl_->scalar("SELECT MAX(offset + length(bytes)) FROM raw_chunks WHERE run_id = ?", run))
             .first;
  impl_->write();
  impl_->raw_statement().bind(1, run).bind(2, it->second).bind(3, received_at_s).bind_blob(4, bytes).run();
  it->second += static_cast<std::int64_t>(bytes.size());
}

void Store::end_run(Id run, double ended_at_s) {
  impl_->write();
  Statement s(impl_->db, "UPDATE runs SET ended_at_s = ? WHERE id = ? AND ended_at_s IS NULL");
  s.bind(1, ended_at_s).bind(2, run).run();
  if (sqlite3_changes(impl_->db) != 1) throw std::runtime_error("run " + std::to_string(run) + " is unknown or already ended");
}

void Store::commit() {
  if (!impl_->in_transaction) return;
  exec(impl_->db, "COMMIT");
  impl_->in_transaction = false;
  impl_->pending = 0;
}

void Store::rollback() {
  if (!impl_->in_transaction) return;
  exec(impl_->db, "ROLLBACK");
  impl_->in_transaction = false;
  impl_->pending = 0;
  impl_->next_sequence.clear();
  impl_->next_offset.clear();
}

std::size_t Store::pending() const { return impl_->pending; }

Id Store::edit_run(Id run, const std::string& field, const std::string& new_value, const std::string& reason,
                   double at_s) {
  static const std::map<std::string, bool> editable = {  // field -> numeric
      {"note", false},     {"kind", false},    {"block", true},     {"speed_kph", true},
      {"rake_deg", true},  {"depth_cm", true}, {"width_cm", true},  {"replicate", true}};
  if (field == "excluded") {
    if (new_value == "yes" || new_value == "1" || new_value == "true") return set_excluded(run, true, reason, at_s);
    if (new_value == "no" || new_value == "0" || new_value == "false") return set_excluded(run, false, reason, at_s);
    throw InputError({"", std::nullopt, "excluded"}, "'" + new_value + "' is not yes or no");
  }
  auto f = editable.find(field);
  if (f == editable.end()) throw InputError({"", std::nullopt, field}, "not an editable field of a run");
  if (reason.empty()) throw InputError({"", std::nullopt, "reason"}, "an edit needs a reason");
  commit();
  exec(impl_->db, "BEGIN IMMEDIATE");
  try {
    Statement old(impl_->db, "SELECT " + field + " FROM runs WHERE id = ?");
    old.bind(1, run);
    if (!old.step()) throw InputError({"", std::nullopt, "run"}, "no run " + std::to_string(run));
    const bool was_null = old.is_null(0);
    const std::string old_value = was_null ? "" : old.text(0);
    Statement log(impl_->db, "INSERT INTO edits(at_s, run_id, field, old_value, new_value, reason) VALUES (?, ?, ?, ?, ?, ?)");
    log.bind(1, at_s).bind(2, run).bind(3, field);
    if (was_null) log.bind_null(4); else log.bind(4, old_value);
    log.bind(5, new_value).bind(6, reason).run();
    const Id edit = sqlite3_last_insert_rowid(impl_->db);
    Statement up(impl_->db, "UPDATE runs SET " + field + " = ?, last_edit_id = ? WHERE id = ?");
    if (f->second) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(new_value, &used);
      } catch (...) {
        used = 0;
      }
      if (used == 0 || used != new_value.size())
        throw InputError({"", std::nullopt, field}, "'" + new_value + "' is not a number");
      up.bind(1, v);
    } else {
      up.bind(1, new_value);
    }
    up.bind(2, edit).bind(3, run).run();
    exec(impl_->db, "COMMIT");
    return edit;
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

Id Store::set_excluded(Id run, bool excluded, const std::string& reason, double at_s) {
  if (reason.empty()) throw InputError({"", std::nullopt, "reason"}, "an exclusion needs a reason");
  commit();
  exec(impl_->db, "BEGIN IMMEDIATE");
  try {
    Statement old(impl_->db, "SELECT excluded FROM runs WHERE id = ?");
    old.bind(1, run);
    if (!old.step()) throw InputError({"", std::nullopt, "run"}, "no run " + std::to_string(run));
    const std::string old_value = old.integer(0) ? "1" : "0";
    Statement log(impl_->db,
                  "INSERT INTO edits(at_s, run_id, field, old_value, new_value, reason) VALUES (?, ?, 'excluded', ?, ?, ?)");
    log.bind(1, at_s).bind(2, run).bind(3, old_value).bind(4, std::string(excluded ? "1" : "0")).bind(5, reason).run();
    const Id edit = sqlite3_last_insert_rowid(impl_->db);
    Statement up(impl_->db, "UPDATE runs SET excluded = ?, excluded_reason = ?, last_edit_id = ? WHERE id = ?");
    up.bind(1, excluded ? 1 : 0).bind(2, excluded ? reason : std::string()).bind(3, edit).bind(4, run).run();
    exec(impl_->db, "COMMIT");
    return edit;
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<SessionRecord> Store::sessions() const {
  Statement s(impl_->db, "SELECT id, started_at_s, source, note, fingerprint FROM sessions ORDER BY id");
  std::vector<SessionRecord> out;
  while (s.step()) out.push_back({s.integer(0), s.real(1), s.text(2), s.text(3), s.text(4)});
  return out;
}

std::optional<SessionRecord> Store::session_with_fingerprint(const std::string& fingerprint) const {
  for (auto& s : sessions())
    if (!fingerprint.empty() && s.fingerprint == fingerprint) return s;
  return std::nullopt;
}

std::vector<RunRecord> Store::runs() const {
  Statement s(impl_->db,
              "SELECT id, session_id, kind, block, speed_kph, rake_deg, depth_cm, width_cm, replicate, started_at_s, "
              "ended_at_s, note, format, source, excluded, excluded_reason FROM runs ORDER BY id");
  std::vector<RunRecord> out;
  auto opt_real = [&](int c) { return s.is_null(c) ? std::nullopt : std::optional<double>(s.real(c)); };
  while (s.step()) {
    RunRecord r;
    r.id = s.integer(0);
    r.session_id = s.integer(1);
    r.info.kind = s.text(2);
    if (!s.is_null(3)) r.info.block = static_cast<int>(s.integer(3));
    r.info.speed_kph = opt_real(4);
    r.info.rake_deg = opt_real(5);
    r.info.depth_cm = opt_real(6);
    r.info.width_cm = s.real(7);
    r.info.replicate = static_cast<int>(s.integer(8));
    r.info.started_at_s = s.real(9);
    r.ended_at_s = opt_real(10);
    r.info.note = s.text(11);
    r.info.format = s.text(12);
    r.info.source = s.text(13);
    r.excluded = s.integer(14) != 0;
    r.excluded_reason = s.text(15);
    out.push_back(std::move(r));
  }
  Statement x(impl_->db, "SELECT run_id, name, value FROM run_extras ORDER BY run_id, position");
  std::map<Id, RunRecord*> by_id;
  for (auto& r : out) by_id[r.id] = &r;
  while (x.step())
    if (auto it = by_id.find(x.integer(0)); it != by_id.end()) it->second->info.extras.emplace_back(x.text(1), x.text(2));
  return out;
}

std::vector<ReadingRow> Store::readings(Id run) const {
  Statement s(impl_->db,
              "SELECT sequence, received_at_s, kN, mode, raw FROM readings WHERE run_id = ? ORDER BY sequence");
  s.bind(1, run);
  std::vector<ReadingRow> out;
  while (s.step()) out.push_back({s.integer(0), s.real(1), s.real(2), s.text(3), s.text(4)});
  return out;
}

std::vector<EventRow> Store::events(Id run) const {
  Statement s(impl_->db, "SELECT id, run_id, at_s, kind, reason, detail, raw, count, duration_s FROM events WHERE run_id = ? "
              "ORDER BY id");
  s.bind(1, run);
  std::vector<EventRow> out;
  while (s.step())
    out.push_back({s.integer(0), s.integer(1), s.real(2), s.text(3), s.text(4), s.text(5), s.blob(6), s.integer(7),
                   s.real(8)});
  return out;
}

std::vector<RawChunk> Store::raw(Id run) const {
  Statement s(impl_->db, "SELECT offset, received_at_s, bytes FROM raw_chunks WHERE run_id = ? ORDER BY offset");
  s.bind(1, run);
  std::vector<RawChunk> out;
  while (s.step()) out.push_back({s.integer(0), s.real(1), s.blob(2)});
  return out;
}

std::vector<EditRecord> Store::edits() const {
  Statement s(impl_->db, "SELECT id, at_s, run_id, field, old_value, new_value, reason FROM edits ORDER BY id");
  std::vector<EditRecord> out;
  while (s.step()) out.push_back({s.integer(0), s.real(1), s.integer(2), s.text(3), s.text(4), s.text(5), s.text(6)});
  return out;
}

}  // namespace draftlab::store

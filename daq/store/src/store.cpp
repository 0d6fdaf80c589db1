#include "draftlab/store/store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <variant>

#include "draftlab/core/error.hpp"
#include "draftlab/core/time.hpp"
#include "sqlite.hpp"

namespace draftlab::store {

namespace detail {

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw SqliteError(db ? sqlite3_extended_errcode(db) : SQLITE_NOMEM,
                    what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

void exec(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  if (const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message); rc != SQLITE_OK) {
    std::string m = message ? message : "unknown error";
    sqlite3_free(message);
    throw SqliteError(sqlite3_extended_errcode(db), "sqlite: " + m);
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
using detail::SqliteError;
using detail::Statement;

namespace fs = std::filesystem;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The writes of the append path as data, so that while the disk is full they can wait in
// memory and be written later, in order, into this store or a rescue copy. Ids are given by
// this writer (it holds the lock, so nobody else takes one).
struct SessionOp {
  Id id;
  double started_at_s;
  std::string source, note, fingerprint;
};
struct RunOp {
  Id id, session;
  RunInfo info;
};
struct ReadingOp {
  Id run;
  std::int64_t sequence;
  double received_at_s, kN;
  std::string mode, raw;
};
struct EventOp {
  Id id, run;
  double at_s;
  std::string kind, reason, detail, raw;
  std::int64_t count;
  double duration_s;
};
struct RawOp {
  Id run;
  std::int64_t offset;
  double received_at_s;
  std::string bytes;
};
struct EndRunOp {
  Id run;
  double ended_at_s;
};
using Op = std::variant<SessionOp, RunOp, ReadingOp, EventOp, RawOp, EndRunOp>;

// Executes ops on one connection, its append statements prepared once, at first use (a store
// created at an older schema version for a migration test never uses them).
class Writer {
 public:
  explicit Writer(sqlite3* db) : db_(db) {}

  void apply(const Op& op) {
    std::visit([this](const auto& o) { write(o); }, op);
  }

 private:
  void write(const SessionOp& o) {
    Statement s(db_, "INSERT INTO sessions(id, started_at_s, source, note, fingerprint) VALUES (?, ?, ?, ?, ?)");
    s.bind(1, o.id).bind(2, o.started_at_s).bind(3, o.source).bind(4, o.note).bind(5, o.fingerprint).run();
  }
  void write(const RunOp& o) {
    const RunInfo& info = o.info;
    Statement s(db_,
                "INSERT INTO runs(id, session_id, kind, block, speed_kph, rake_deg, depth_cm, width_cm, replicate, "
                "started_at_s, note, format, source) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.bind(1, o.id).bind(2, o.session).bind(3, info.kind).bind(4, info.block).bind(5, info.speed_kph);
    s.bind(6, info.rake_deg).bind(7, info.depth_cm).bind(8, info.width_cm).bind(9, info.replicate);
    s.bind(10, info.started_at_s).bind(11, info.note).bind(12, info.format).bind(13, info.source).run();
    if (!info.extras.empty()) {
      Statement x(db_, "INSERT INTO run_extras(run_id, position, name, value) VALUES (?, ?, ?, ?)");
      int position = 0;
      for (const auto& [name, value] : info.extras)
        x.bind(1, o.id).bind(2, position++).bind(3, name).bind(4, value).run();
    }
  }
  void write(const ReadingOp& o) {
    if (!reading_.prepared())
      reading_ = Statement(db_,
                           "INSERT INTO readings(run_id, sequence, received_at_s, kN, mode, raw) "
                           "VALUES (?, ?, ?, ?, ?, ?)");
    reading_.bind(1, o.run).bind(2, o.sequence).bind(3, o.received_at_s).bind(4, o.kN).bind(5, o.mode);
    reading_.bind(6, o.raw).run();
  }
  void write(const EventOp& o) {
    if (!event_.prepared())
      event_ = Statement(db_,
                         "INSERT INTO events(id, run_id, at_s, kind, reason, detail, raw, count, duration_s) "
                         "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    event_.bind(1, o.id).bind(2, o.run).bind(3, o.at_s).bind(4, o.kind).bind(5, o.reason).bind(6, o.detail);
    if (o.raw.empty())
      event_.bind_null(7);
    else
      event_.bind_blob(7, o.raw);
    event_.bind(8, o.count).bind(9, o.duration_s).run();
  }
  void write(const RawOp& o) {
    if (!raw_.prepared())
      raw_ = Statement(db_, "INSERT INTO raw_chunks(run_id, offset, received_at_s, bytes) VALUES (?, ?, ?, ?)");
    raw_.bind(1, o.run).bind(2, o.offset).bind(3, o.received_at_s).bind_blob(4, o.bytes).run();
  }
  void write(const EndRunOp& o) {
    Statement s(db_, "UPDATE runs SET ended_at_s = ? WHERE id = ? AND ended_at_s IS NULL");
    s.bind(1, o.ended_at_s).bind(2, o.run).run();
    if (sqlite3_changes(db_) != 1)
      throw std::runtime_error("run " + std::to_string(o.run) + " is unknown or already ended");
  }

  sqlite3* db_;
  Statement reading_, event_, raw_;
};

// The writer lock: an flock on PATH.lock, released by the kernel when the holder dies, so a
// crashed logger never leaves a store locked. The file names the holder for the refusal.
class WriterLock {
 public:
  WriterLock() = default;
  explicit WriterLock(const std::string& db_path);
  WriterLock(WriterLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  WriterLock& operator=(WriterLock&& o) noexcept {
    std::swap(fd_, o.fd_);
    return *this;
  }
  ~WriterLock() {
    if (fd_ < 0) return;
    // Emptied before the unlock: a stale description would mislead the next refusal.
    if (::ftruncate(fd_, 0) != 0) {
    }
    ::close(fd_);
  }

 private:
  int fd_ = -1;
};

std::string lock_path(const std::string& db_path) { return db_path + ".lock"; }

std::string this_command() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : all)
    if (c == '\0' || c == '\n') c = ' ';
  while (!all.empty() && all.back() == ' ') all.pop_back();
  if (all.size() > 300) all = all.substr(0, 300) + "...";
  return all;
}

std::string holder_of(const std::string& lock) {
  std::ifstream in(lock);
  std::map<std::string, std::string> info;
  for (std::string line; std::getline(in, line);)
    if (const auto eq = line.find('='); eq != std::string::npos) info[line.substr(0, eq)] = line.substr(eq + 1);
  if (info.empty()) return "a writer that is just starting (its details are not written yet)";
  return "pid " + info["pid"] + " on host " + info["host"] + ", since " + info["since"] + ": " + info["command"];
}

WriterLock::WriterLock(const std::string& db_path) {
  const std::string lock = lock_path(db_path);
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int e = errno;
    const fs::path folder = fs::path(db_path).parent_path();
    if (e == ENOENT) throw InputError({db_path, std::nullopt, ""}, "its folder " + folder.string() + " does not exist");
    throw InputError({db_path, std::nullopt, ""},
                     "cannot write beside the store (" + lock + ": " + std::strerror(e) +
                         "); a read-only store can be read by runs, export and compare, not written");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e != EWOULDBLOCK) throw std::runtime_error("cannot lock " + lock + ": " + std::strerror(e));
    throw StoreLocked({db_path, std::nullopt, ""},
                      "in use by another writer, " + holder_of(lock) +
                          ". One writer at a time: wait for it to end, or use another store; runs, export "
                          "and compare can read it meanwhile (lock " + lock + ")");
  }
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  const std::string text = "pid=" + std::to_string(getpid()) + "\nhost=" + host + "\nsince=" + format_utc(now_s()) +
                           "\ncommand=" + this_command() + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
    // The lock holds all the same; only the refusal's description of it would be missing.
  }
}

// A user's path that is not a store at all is theirs to fix: exit 2 naming it.
void check_store_file(const std::string& path, bool may_be_absent) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st)) {
    if (may_be_absent) return;
    throw InputError({path, std::nullopt, "--db"}, "no such database");
  }
  if (fs::is_directory(st)) throw InputError({path, std::nullopt, ""}, "is a folder, not a store (give its .db file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, std::nullopt, ""}, std::string("cannot read it: ") + std::strerror(errno));
  char head[16] = {};
  in.read(head, sizeof head);
  const auto n = in.gcount();
  if (n == 0 && may_be_absent) return;  // an empty file: SQLite makes a new store of it
  if (n < 16 || std::memcmp(head, "SQLite format 3", 16) != 0)
    throw InputError({path, std::nullopt, ""}, "not a draftlab store: not a SQLite database file");
}

std::string uri_of(const std::string& path, const std::string& query) {
  std::string uri = "file:";
  for (const unsigned char c : fs::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c >= 0x7f) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      uri += buf;
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?" + query;
}

}  // namespace

struct Store::Impl {
  std::string path;
  sqlite3* db = nullptr;
  bool read_only = false;
  WriterLock lock;
  std::unique_ptr<Writer> writer;
  bool in_transaction = false;
  std::size_t pending = 0;
  std::map<Id, std::int64_t> next_sequence;
  std::map<Id, std::int64_t> next_offset;
  std::optional<Id> next_session_id, next_run_id, next_event_id;
  bool hold_when_full = false;
  std::vector<Op> held;          // with hold_when_full: every write since the last commit
  std::optional<double> outage;  // since when writes fail for a full disk
  std::string outage_why;

  ~Impl() {
    writer.reset();
    if (db) sqlite3_close(db);
  }

  Id next_id(std::optional<Id>& next, const char* table) {
    if (!next) {
      Statement s(db, std::string("SELECT COALESCE(MAX(id), 0) + 1 FROM ") + table);
      s.step();
      next = s.integer(0);
    }
    return (*next)++;
  }

  // After a failure SQLite may or may not have ended the transaction itself.
  void rollback_quietly() {
    if (!sqlite3_get_autocommit(db)) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    in_transaction = false;
  }

  // A write the disk refused now (full, or a write error such as an exceeded quota) that a
  // later retry may get through; anything else is a bug or a broken store.
  static bool refused(const SqliteError& e) { return e.code() == SQLITE_FULL || e.code() == SQLITE_IOERR; }
  bool full(const SqliteError& e) const { return hold_when_full && refused(e); }
  void begin_outage(const SqliteError& e) {
    outage = now_s();
    outage_why = e.code() == SQLITE_FULL ? "disk full" : std::string("write error: ") + e.what();
  }

  void submit(Op op) {
    if (outage) {
      held.push_back(std::move(op));
      ++pending;
      return;
    }
    try {
      if (!in_transaction) {
        exec(db, "BEGIN IMMEDIATE");
        in_transaction = true;
      }
      writer->apply(op);
    } catch (const SqliteError& e) {
      if (!full(e)) throw;
      // A spill of the page cache hit the full disk: everything since the last commit is in
      // `held`; the transaction goes, the writes wait.
      rollback_quietly();
      begin_outage(e);
    }
    if (hold_when_full) held.push_back(std::move(op));
    ++pending;
  }

  // Writes the held ops in one transaction; false if the disk is still full.
  bool retry_held() {
    try {
      exec(db, "BEGIN IMMEDIATE");
      in_transaction = true;
      for (const Op& op : held) writer->apply(op);
      exec(db, "COMMIT");
      in_transaction = false;
    } catch (const SqliteError& e) {
      rollback_quietly();
      if (refused(e)) return false;
      throw;
    }
    return true;
  }

  std::optional<std::string> why_lost() const {
    if (read_only || !db) return std::nullopt;
    int moved = 0;
    if (sqlite3_file_control(db, "main", SQLITE_FCNTL_HAS_MOVED, &moved) != SQLITE_OK || !moved) return std::nullopt;
    std::error_code ec;
    const fs::path folder = fs::absolute(path).parent_path();
    if (!fs::exists(folder, ec)) return "the store " + path + " is gone: its folder " + folder.string() + " was deleted or moved";
    if (!fs::exists(path, ec)) return "the store " + path + " is gone: the file was deleted or moved";
    return "the store " + path + " was replaced by another file";
  }

  void check_still_there() const {
    if (auto why = why_lost()) throw StoreLost(*why + " while it was open; nothing written since is there");
  }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;

Store::~Store() {
  if (impl_ && (impl_->in_transaction || impl_->outage)) {
    try {
      try_commit();
    } catch (...) {
      // A destructor cannot report; the transaction rolls back when the connection closes.
    }
  }
}

namespace {

sqlite3* open_connection(const std::string& name, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(name.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string m = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open database " + name + ": " + m);
  }
  sqlite3_busy_timeout(db, 5000);
  return db;
}

// A writer's connection; the lock is taken first, so nothing is touched while another writes.
std::unique_ptr<Store::Impl> connect_writer(const std::string& path, int flags) {
  auto impl = std::make_unique<Store::Impl>();
  // An in-memory database is private to its connection: no other process can write it.
  if (path != ":memory:") impl->lock = WriterLock(path);
  impl->path = path;
  impl->db = open_connection(path, flags);
  impl->writer = std::make_unique<Writer>(impl->db);
  if (sqlite3_db_readonly(impl->db, "main") == 1)
    throw InputError({path, std::nullopt, ""},
                     "the store is read-only: runs, export and compare can read it; to log into it, copy it to a "
                     "writable folder");
  try {
    exec(impl->db, "PRAGMA journal_mode = WAL");
    exec(impl->db, "PRAGMA synchronous = FULL");
    exec(impl->db, "PRAGMA foreign_keys = ON");
  } catch (const SqliteError& e) {
    if (e.code() == SQLITE_NOTADB) throw InputError({path, std::nullopt, ""}, "not a draftlab store: not a SQLite database file");
    throw;
  }
  return impl;
}

void probe(sqlite3* db) { exec(db, "SELECT count(*) FROM sqlite_master"); }

// A reader's connection. A WAL store in a read-only folder cannot get its shared-memory file;
// when no WAL content is waiting (the store was closed cleanly) it is read as immutable.
std::unique_ptr<Store::Impl> connect_reader(const std::string& path) {
  auto impl = std::make_unique<Store::Impl>();
  impl->path = path;
  impl->read_only = true;
  impl->db = open_connection(path, SQLITE_OPEN_READONLY);
  try {
    probe(impl->db);
  } catch (const SqliteError& e) {
    if (e.code() == SQLITE_NOTADB) throw InputError({path, std::nullopt, ""}, "not a draftlab store: not a SQLite database file");
    if (e.code() != SQLITE_READONLY && e.code() != SQLITE_CANTOPEN) throw;
    std::error_code ec;
    const auto wal_bytes = fs::file_size(path + "-wal", ec);
    if (!ec && wal_bytes > 0)
      throw InputError({path, std::nullopt, ""},
                       "its folder is read-only and it was not closed cleanly (" + path + "-wal holds " +
                           std::to_string(wal_bytes) + " bytes not yet in it): copy the folder somewhere writable "
                           "to read it");
    sqlite3_close(impl->db);
    impl->db = open_connection(uri_of(path, "immutable=1"), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
    probe(impl->db);
  }
  return impl;
}

}  // namespace

Store Store::open(const std::string& path) {
  check_store_file(path, true);
  auto impl = connect_writer(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  detail::migrate(impl->db, kSchemaVersion);
  return Store(std::move(impl));
}

Store Store::create_at_version(const std::string& path, int schema_version) {
  auto impl = connect_writer(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  detail::migrate(impl->db, schema_version);
  return Store(std::move(impl));
}

Store Store::open_existing(const std::string& path) {
  check_store_file(path, false);
  auto impl = connect_writer(path, SQLITE_OPEN_READWRITE);
  const int v = detail::user_version(impl->db);
  if (v == 0) throw InputError({path, std::nullopt, "--db"}, "not a draftlab database (no schema)");
  detail::migrate(impl->db, kSchemaVersion);
  return Store(std::move(impl));
}

Store Store::open_read_only(const std::string& path) {
  check_store_file(path, false);
  auto impl = connect_reader(path);
  const int v = detail::user_version(impl->db);
  if (v == 0) throw InputError({path, std::nullopt, "--db"}, "not a draftlab database (no schema)");
  if (v > kSchemaVersion)
    throw std::runtime_error(path + ": the database has schema version " + std::to_string(v) +
                             ", newer than this draftlab (" + std::to_string(kSchemaVersion) + ")");
  if (v < kSchemaVersion) {
    // Reading needs the current tables; the upgrade is the one write a reader makes.
    impl.reset();
    try {
      open_existing(path);
    } catch (const InputError& e) {
      throw InputError({path, std::nullopt, ""}, "schema version " + std::to_string(v) + " is older than this "
                       "draftlab's " + std::to_string(kSchemaVersion) + " and cannot be upgraded here (" +
                       e.what() + ")");
    }
    impl = connect_reader(path);
  }
  return Store(std::move(impl));
}

int Store::schema_version() const { return detail::user_version(impl_->db); }
const std::string& Store::path() const { return impl_->path; }
bool Store::read_only() const { return impl_->read_only; }

Id Store::begin_session(const std::string& source, const std::string& note, double started_at_s,
                        const std::string& fingerprint) {
  const Id id = impl_->next_id(impl_->next_session_id, "sessions");
  impl_->submit(SessionOp{id, started_at_s, source, note, fingerprint});
  return id;
}

Id Store::begin_run(Id session, const RunInfo& info) {
  const Id run = impl_->next_id(impl_->next_run_id, "runs");
  impl_->submit(RunOp{run, session, info});
  impl_->next_sequence[run] = 1;
  impl_->next_offset[run] = 0;
  return run;
}

std::int64_t Store::append_reading(Id run, double received_at_s, double kN, const std::string& mode,
                                   const std::string& raw) {
  auto it = impl_->next_sequence.find(run);
  if (it == impl_->next_sequence.end()) {
    Statement s(impl_->db, "SELECT COALESCE(MAX(sequence), 0) + 1 FROM readings WHERE run_id = ?");
    s.bind(1, run).step();
    it = impl_->next_sequence.emplace(run, s.integer(0)).first;
  }
  const std::int64_t sequence = it->second;
  impl_->submit(ReadingOp{run, sequence, received_at_s, kN, mode, raw});
  ++it->second;
  return sequence;
}

Id Store::append_event(Id run, double at_s, const std::string& kind, const std::string& reason,
                       const std::string& detail, const std::string& raw, std::int64_t count,
                       double duration_s) {
  const Id id = impl_->next_id(impl_->next_event_id, "events");
  impl_->submit(EventOp{id, run, at_s, kind, reason, detail, raw, count, duration_s});
  return id;
}

void Store::append_raw(Id run, double received_at_s, const std::string& bytes) {
  if (bytes.empty()) return;
  auto it = impl_->next_offset.find(run);
  if (it == impl_->next_offset.end()) {
    Statement s(impl_->db, "SELECT COALESCE(MAX(offset + length(bytes)), 0) FROM raw_chunks WHERE run_id = ?");
    s.bind(1, run).step();
    it = impl_->next_offset.emplace(run, s.integer(0)).first;
  }
  impl_->submit(RawOp{run, it->second, received_at_s, bytes});
  it->second += static_cast<std::int64_t>(bytes.size());
}

void Store::end_run(Id run, double ended_at_s) { impl_->submit(EndRunOp{run, ended_at_s}); }

bool Store::try_commit() {
  auto& m = *impl_;
  if (m.outage) {
    if (!m.retry_held()) return false;
    m.outage.reset();
  } else if (m.in_transaction) {
    try {
      exec(m.db, "COMMIT");
      m.in_transaction = false;
    } catch (const SqliteError& e) {
      const bool hold = m.full(e);
      m.rollback_quietly();
      if (!hold) {
        if (m.hold_when_full) {
          m.begin_outage(e);  // not worth a retry, but kept for the rescue copy
        } else {
          m.pending = 0;
          m.held.clear();
        }
        throw;
      }
      m.begin_outage(e);
      return false;
    }
  }
  m.pending = 0;
  m.held.clear();
  m.check_still_there();
  return true;
}

void Store::commit() {
  if (!try_commit())
    throw std::runtime_error("cannot write " + impl_->path + ": " + impl_->outage_why + " (" +
                             std::to_string(impl_->held.size()) + " writes held in memory)");
}

void Store::rollback() {
  auto& m = *impl_;
  if (m.in_transaction) exec(m.db, "ROLLBACK");
  m.in_transaction = false;
  m.outage.reset();
  m.held.clear();
  m.pending = 0;
  m.next_sequence.clear();
  m.next_offset.clear();
  m.next_session_id.reset();
  m.next_run_id.reset();
  m.next_event_id.reset();
}

std::size_t Store::pending() const { return impl_->pending; }

void Store::hold_writes_when_full(bool on) { impl_->hold_when_full = on; }

std::optional<Outage> Store::outage() const {
  if (!impl_->outage) return std::nullopt;
  Outage o;
  o.since_s = *impl_->outage;
  o.why = impl_->outage_why;
  o.held_writes = impl_->held.size();
  for (const Op& op : impl_->held) o.held_readings += std::holds_alternative<ReadingOp>(op);
  return o;
}

std::optional<std::string> Store::lost() const { return impl_->why_lost(); }

std::string Store::rescue() {
  auto& m = *impl_;
  if (m.in_transaction) {
    // Committed into the open connection (if its file is deleted, into the unlinked file).
    try {
      exec(m.db, "COMMIT");
      m.in_transaction = false;
      m.held.clear();
    } catch (const SqliteError& e) {
      m.rollback_quietly();
      if (!m.full(e)) throw;
      m.begin_outage(e);
    }
  }
  std::vector<fs::path> folders;
  std::error_code ec;
  const fs::path own = fs::absolute(m.path, ec).parent_path();
  if (fs::is_directory(own, ec)) folders.push_back(own);
  if (const auto cwd = fs::current_path(ec); !ec) folders.push_back(cwd);
  if (const char* tmp = std::getenv("TMPDIR"); tmp && *tmp) folders.emplace_back(tmp);
  folders.emplace_back("/tmp");
  char stamp[32];
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  const std::string stem = fs::path(m.path).stem().string();
  std::string tried;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    bool seen = false;
    for (std::size_t j = 0; j < i; ++j) seen = seen || fs::equivalent(folders[i], folders[j], ec);
    if (seen) continue;
    fs::path target = folders[i] / (stem + ".rescued-" + stamp + ".db");
    for (int n = 2; fs::exists(target, ec); ++n) target = folders[i] / (stem + ".rescued-" + stamp + "-" + std::to_string(n) + ".db");
    try {
      Statement vacuum(m.db, "VACUUM INTO ?");
      vacuum.bind(1, target.string()).run();
      if (!m.held.empty()) {
        sqlite3* copy = open_connection(target.string(), SQLITE_OPEN_READWRITE);
        try {
          Writer w(copy);
          exec(copy, "BEGIN IMMEDIATE");
          for (const Op& op : m.held) w.apply(op);
          exec(copy, "COMMIT");
        } catch (...) {
          sqlite3_close(copy);
          throw;
        }
        sqlite3_close(copy);
      }
      return target.string();
    } catch (const std::exception& e) {
      fs::remove(target, ec);
      tried += "\n  " + target.string() + ": " + e.what();
    }
  }
  throw std::runtime_error("no rescue copy could be written:" + tried);
}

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

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "draftlab/core/error.hpp"
#include "draftlab/store/store.hpp"

using namespace draftlab::store;
namespace fs = std::filesystem;

namespace {

std::string fresh_path(const std::string& name) {
  auto dir = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "daq_store" / "tmp";
  fs::create_directories(dir);
  auto p = dir / (name + ".db");
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(p.string() + suffix);
  return p.string();
}

// Runs SQL on a second connection, as another process would; returns the SQLite status.
int other_connection(const std::string& path, const std::string& sql, std::string* first_value = nullptr) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
  if (rc == SQLITE_OK) {
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW && first_value) *first_value = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    if (rc == SQLITE_ROW || rc == SQLITE_DONE) rc = SQLITE_OK;
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return rc;
}

RunInfo treatment() {
  RunInfo r;
  r.block = 2;
  r.speed_kph = 3;
  r.rake_deg = 45;
  r.depth_cm = 25;
  r.started_at_s = 1000;
  r.extras = {{"attained_depth_cm", "23.5"}, {"run_order", "7"}};
  return r;
}

}  // namespace

TEST(Store, CreatesTheCurrentSchemaInWalMode) {
  auto path = fresh_path("schema");
  auto s = Store::open(path);
  EXPECT_EQ(s.schema_version(), kSchemaVersion);
  std::string mode;
  other_connection(path, "PRAGMA journal_mode", &mode);
  EXPECT_EQ(mode, "wal");
}

TEST(Store, KeepsRunsReadingsEventsAndRawBytes) {
  auto s = Store::open(fresh_path("roundtrip"));
  auto session = s.begin_session("test", "", 999);
  auto run = s.begin_run(session, treatment());
  EXPECT_EQ(s.append_reading(run, 1000.1, 3.25, "gross", "   3.25 kN GROSS\r\n"), 1);
  EXPECT_EQ(s.append_reading(run, 1000.2, 3.5, "net", "   3.50 kN NET  \r\n"), 2);
  s.append_event(run, 1000.15, "rejected", "two_signs", "tension has two signs", "  --3.2 kN GROSS\r\n");
  s.append_raw(run, 1000.1, std::string("\xFF\x00ab", 4));
  s.append_raw(run, 1000.2, "cd");
  s.end_run(run, 1001);
  s.commit();

  auto runs = s.runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].info.block, 2);
  EXPECT_EQ(runs[0].info.depth_cm, 25);
  EXPECT_EQ(runs[0].ended_at_s, 1001);
  EXPECT_EQ(runs[0].info.extras, treatment().extras);
  auto r = s.readings(run);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].mode, "net");
  EXPECT_EQ(r[1].kN, 3.5);
  auto e = s.events(run);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].reason, "two_signs");
  auto raw = s.raw(run);
  ASSERT_EQ(raw.size(), 2u);
  EXPECT_EQ(raw[0].bytes, std::string("\xFF\x00ab", 4));  // binary-safe, NUL included
  EXPECT_EQ(raw[1].offset, 4);
}

TEST(Store, WritesBecomeVisibleToOthersOnlyAtCommit) {
  auto path = fresh_path("batch");
  auto s = Store::open(path);
  auto run = s.begin_run(s.begin_session("test", "", 0), treatment());
  s.commit();
  for (int i = 0; i < 10; ++i) s.append_reading(run, i, i, "gross", "x");
  EXPECT_EQ(s.pending(), 10u);
  std::string n;
  other_connection(path, "SELECT COUNT(*) FROM readings", &n);
  EXPECT_EQ(n, "0");
  s.commit();
  other_connection(path, "SELECT COUNT(*) FROM readings", &n);
  EXPECT_EQ(n, "10");
  EXPECT_EQ(s.pending(), 0u);
}

TEST(Store, RollbackLeavesTheDatabaseAsItWas) {
  auto s = Store::open(fresh_path("rollback"));
  s.begin_run(s.begin_session("test", "", 0), treatment());
  s.rollback();
  EXPECT_TRUE(s.runs().empty());
  EXPECT_TRUE(s.sessions().empty());
}

TEST(Store, StoredReadingsEventsAndBytesCannotBeChangedOrDeleted) {
  auto path = fresh_path("immutable");
  {
    auto s = Store::open(path);
    auto run = s.begin_run(s.begin_session("test", "", 0), treatment());
    s.append_reading(run, 1, 1, "gross", "x");
    s.append_event(run, 1, "dropout", "", "");
    s.append_raw(run, 1, "x");
    s.commit();
  }
  for (const char* sql : {"UPDATE readings SET kN = 2", "DELETE FROM readings", "UPDATE events SET kind = 'x'",
                          "DELETE FROM events", "UPDATE raw_chunks SET bytes = 'y'", "DELETE FROM raw_chunks",
                          "DELETE FROM runs", "DELETE FROM sessions", "UPDATE sessions SET source = 'x'"})
    EXPECT_NE(other_connection(path, sql), SQLITE_OK) << sql;
}

TEST(Store, AnEndedRunChangesOnlyThroughALoggedEdit) {
  auto path = fresh_path("edit");
  auto s = Store::open(path);
  auto run = s.begin_run(s.begin_session("test", "", 0), treatment());
  s.end_run(run, 5);
  s.commit();
  EXPECT_THROW(s.end_run(run, 6), std::runtime_error);
  s.rollback();
  EXPECT_NE(other_connection(path, "UPDATE runs SET depth_cm = 40"), SQLITE_OK);
  s.edit_run(run, "depth_cm", "40", "tine was set to the 40 cm hole", 10);
  EXPECT_EQ(s.runs()[0].info.depth_cm, 40);
  auto edits = s.edits();
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].old_value, "25.0");
  EXPECT_EQ(edits[0].new_value, "40");
  EXPECT_EQ(edits[0].reason, "tine was set to the 40 cm hole");
  EXPECT_THROW(s.edit_run(run, "depth_cm", "deep", "x", 11), std::runtime_error);
  EXPECT_THROW(s.edit_run(run, "ended_at_s", "1", "x", 11), std::runtime_error);
  EXPECT_EQ(s.edits().size(), 1u);  // failed edits leave no trace
}

TEST(Store, MigratesAVersion1DatabaseKeepingItsData) {
  auto path = fresh_path("migrate");
  {
    auto old = Store::create_at_version(path, 1);
    RunInfo info = treatment();
    info.extras.clear();  // version 1 has no extras
    auto run = old.begin_run(old.begin_session("old", "", 0), info);
    old.append_reading(run, 1, 1.5, "gross", "x");
    old.end_run(run, 2);
    old.commit();
    EXPECT_EQ(old.schema_version(), 1);
  }
  auto s = Store::open(path);
  EXPECT_EQ(s.schema_version(), kSchemaVersion);
  ASSERT_EQ(s.runs().size(), 1u);
  EXPECT_EQ(s.readings(s.runs()[0].id)[0].kN, 1.5);
  s.edit_run(s.runs()[0].id, "note", "checked", "migration test", 3);
  EXPECT_EQ(s.runs()[0].info.note, "checked");
}

TEST(Store, OpenExistingRefusesAMissingFile) {
  EXPECT_THROW(Store::open_existing(fresh_path("missing")), draftlab::InputError);
}

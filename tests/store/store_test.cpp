#include <grp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "scratch.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/store/store.hpp"
#include "full_disk_vfs.hpp"

using namespace draftlab::store;
namespace fs = std::filesystem;

namespace {

std::string fresh_path(const std::string& name) { return draftlab::testing::fresh_database("store", name).string(); }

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

// ---- Opening: one writer, readers beside it and on read-only media, user mistakes ----

namespace {

fs::path scratch_folder(const std::string& name) {
  // Under /tmp, which an unprivileged user can reach, for the read-only cases run as one.
  const fs::path d = fs::temp_directory_path() / ("draftlab-store-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs fn in a child process and returns its exit status. unprivileged: as user nobody when
// the tests run as root (root ignores file modes, so a read-only store would not be one).
int in_child(const std::function<int()>& fn, bool unprivileged = false) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    int rc = 99;
    try {
      if (unprivileged && geteuid() == 0 && (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0))
        _exit(98);
      rc = fn();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
      rc = 97;
    }
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string message_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Before: a second writer opened the store and one of the two died on SQLite's 5 s busy
// timeout mid-run. Now it is refused at once, told who holds the store; a reader still reads.
TEST(StoreOpening, ASecondWriterIsRefusedNamingTheHolderWhileReadersRead) {
  const fs::path dir = scratch_folder("lock");
  const std::string path = (dir / "field.db").string();
  int to_child[2], to_parent[2];
  ASSERT_EQ(pipe(to_child), 0);
  ASSERT_EQ(pipe(to_parent), 0);
  std::fflush(nullptr);
  const pid_t holder = fork();
  if (holder == 0) {
    auto s = Store::open(path);
    const auto run = s.begin_run(s.begin_session("holder", "", 0), treatment());
    s.append_reading(run, 1, 2.5, "gross", "x");
    s.commit();
    char c = 'r';
    if (write(to_parent[1], &c, 1) != 1 || read(to_child[0], &c, 1) != 1) _exit(1);
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(to_parent[0], &c, 1), 1);
  try {
    Store::open(path);
    ADD_FAILURE() << "a second writer was let in";
  } catch (const StoreLocked& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("pid " + std::to_string(holder)), std::string::npos) << m;
    EXPECT_NE(m.find("test_store"), std::string::npos) << m;  // the holder's command
  }
  EXPECT_THROW(Store::open_existing(path), StoreLocked);
  {
    const auto reader = Store::open_read_only(path);
    ASSERT_EQ(reader.runs().size(), 1u);
    EXPECT_EQ(reader.readings(reader.runs()[0].id).size(), 1u);
  }
  ASSERT_EQ(write(to_child[1], &c, 1), 1);
  int status = 0;
  waitpid(holder, &status, 0);
  EXPECT_EQ(status, 0);
  // The lock died with its holder: the next writer gets in.
  auto s = Store::open(path);
  EXPECT_EQ(s.runs().size(), 1u);
  fs::remove_all(dir);
}

// Six processes opening one new store at the same moment: before, they raced the schema
// set-up ("table sessions already exists", "database is locked"); now each either is the
// writer or is refused as a second writer, and the schema is set up once.
TEST(StoreOpening, SimultaneousStartsOnANewStoreNeverRaceTheSchema) {
  const fs::path dir = scratch_folder("race");
  const std::string path = (dir / "new.db").string();
  int gate[2];
  ASSERT_EQ(pipe(gate), 0);
  std::vector<pid_t> children;
  std::fflush(nullptr);
  for (int i = 0; i < 6; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      close(gate[1]);
      char c;
      if (read(gate[0], &c, 1) != 0) _exit(90);  // released together when the parent closes it
      try {
        auto s = Store::open(path);
        s.begin_session("racer", "", 0);
        s.commit();
        usleep(200'000);
        _exit(0);
      } catch (const StoreLocked&) {
        _exit(3);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "racer: %s\n", e.what());
        _exit(1);
      }
    }
    children.push_back(pid);
  }
  close(gate[0]);
  close(gate[1]);
  int writers = 0;
  for (const pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    const int rc = WEXITSTATUS(status);
    EXPECT_TRUE(rc == 0 || rc == 3) << "a start failed otherwise than as a refused second writer: " << rc;
    writers += rc == 0;
  }
  EXPECT_GE(writers, 1);
  const auto s = Store::open_read_only(path);
  EXPECT_EQ(s.schema_version(), kSchemaVersion);
  EXPECT_EQ(s.sessions().size(), static_cast<std::size_t>(writers));
  fs::remove_all(dir);
}

TEST(StoreOpening, APathThatIsNotAStoreIsTheUsersMistakeNamingTheFile) {
  const fs::path dir = scratch_folder("notdb");
  const std::string text = (dir / "notes.db").string();
  std::ofstream(text) << "block,speed_kph\n1,3\n";
  for (auto open : {&Store::open, &Store::open_existing, &Store::open_read_only}) {
    try {
      open(text);
      ADD_FAILURE() << "a CSV file opened as a store";
    } catch (const draftlab::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text + ": not a draftlab store: not a SQLite database"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(std::ifstream(text).rdbuf()->in_avail() > 0, true);  // left as it was
  EXPECT_THROW(Store::open_read_only(dir.string()), draftlab::InputError);
  EXPECT_THROW(Store::open((dir / "no-such-folder" / "x.db").string()), draftlab::InputError);
  fs::remove_all(dir);
}

// An archive or a USB stick: before, reading a store in a read-only folder failed ("attempt to
// write a readonly database": WAL needs its -shm file). Run as an unprivileged user.
TEST(StoreOpening, AStoreInAReadOnlyFolderCanBeReadButNotWritten) {
  const fs::path dir = scratch_folder("readonly");
  const std::string path = (dir / "archive.db").string();
  {
    auto s = Store::open(path);
    const auto run = s.begin_run(s.begin_session("field", "", 0), treatment());
    for (int i = 0; i < 5; ++i) s.append_reading(run, i, 1.0 + i, "gross", "x");
    s.end_run(run, 9);
    s.commit();
  }
  fs::remove(path + ".lock");
  fs::permissions(path, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                           fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  EXPECT_EQ(in_child(
                [&] {
                  const auto s = Store::open_read_only(path);
                  if (!s.read_only() || s.runs().size() != 1 || s.readings(s.runs()[0].id).size() != 5) return 1;
                  return 0;
                },
                true),
            0);
  EXPECT_EQ(in_child(
                [&] {
                  const std::string m = message_of([&] { Store::open(path); });
                  std::fprintf(stderr, "writer refused: %s\n", m.c_str());
                  return m.find(path) != std::string::npos && m.find("read") != std::string::npos ? 0 : 1;
                },
                true),
            0);
  EXPECT_FALSE(fs::exists(path + "-wal"));  // nothing written
  fs::permissions(dir, fs::perms::owner_all);
  fs::remove_all(dir);
}

// ---- The store's folder deleted while a writer has it open ----

// Before: commits went on into the deleted file and every reading was gone at exit. Now the
// next commit says so, and rescue() writes what the connection still holds to a named file.
TEST(StoreLoss, AFolderDeletedUnderTheWriterIsDetectedAtTheNextCommitAndRescued) {
  const fs::path dir = scratch_folder("lost");
  const std::string path = (dir / "field.db").string();
  auto s = Store::open(path);
  const auto run = s.begin_run(s.begin_session("field", "", 0), treatment());
  for (int i = 0; i < 10; ++i) s.append_reading(run, i, i, "gross", "x");
  s.commit();
  EXPECT_FALSE(s.lost());
  fs::remove_all(dir);
  for (int i = 10; i < 20; ++i) s.append_reading(run, i, i, "gross", "x");
  EXPECT_THROW(s.commit(), StoreLost);
  ASSERT_TRUE(s.lost());
  EXPECT_NE(s.lost()->find("folder"), std::string::npos) << *s.lost();
  s.end_run(run, 30);
  const std::string rescued = s.rescue();
  EXPECT_NE(rescued.find("field.rescued-"), std::string::npos) << rescued;
  const auto copy = Store::open_read_only(rescued);
  ASSERT_EQ(copy.runs().size(), 1u);
  EXPECT_EQ(copy.runs()[0].ended_at_s, 30);
  EXPECT_EQ(copy.readings(run).size(), 20u);
  fs::remove(rescued);
}

// ---- A full disk (SQLITE_FULL from a VFS over the real one: tests/support/full_disk_vfs.hpp) ----

// Before: the commit failed with "database or disk is full", the transaction went, and the
// logger died with its readings. Now the writes wait in memory, in order, and go in when
// space returns.
TEST(StoreFullDisk, WritesHeldThroughAFullDiskAreStoredInOrderWhenSpaceReturns) {
  draftlab::testing::FullDiskVfs::install();
  const fs::path dir = scratch_folder("full");
  const std::string path = (dir / "field.db").string();
  auto s = Store::open(path);
  s.hold_writes_when_full(true);
  const auto run = s.begin_run(s.begin_session("field", "", 0), treatment());
  s.append_reading(run, 0, 0, "gross", "x");
  ASSERT_TRUE(s.try_commit());
  draftlab::testing::FullDiskVfs::set_full(dir.string());
  for (int i = 1; i <= 50; ++i) s.append_reading(run, i, i, "gross", "x");
  s.append_event(run, 25, "dropout", "", "");
  s.append_raw(run, 1, "abc");
  EXPECT_FALSE(s.try_commit());
  ASSERT_TRUE(s.outage());
  EXPECT_EQ(s.outage()->held_readings, 50u);
  for (int i = 51; i <= 100; ++i) s.append_reading(run, i, i, "gross", "x");
  s.end_run(run, 101);
  EXPECT_FALSE(s.try_commit());  // still full: retried, held again
  EXPECT_EQ(s.outage()->held_readings, 100u);
  EXPECT_GT(draftlab::testing::FullDiskVfs::failed_writes(), 0);
  draftlab::testing::FullDiskVfs::set_full("");
  EXPECT_TRUE(s.try_commit());
  EXPECT_FALSE(s.outage());
  const auto readings = Store::open_read_only(path).readings(run);
  ASSERT_EQ(readings.size(), 101u);
  for (std::size_t i = 0; i < readings.size(); ++i) {
    EXPECT_EQ(readings[i].sequence, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(readings[i].kN, static_cast<double>(i));
  }
  EXPECT_EQ(s.events(run).size(), 1u);
  EXPECT_EQ(s.raw(run).size(), 1u);
  EXPECT_EQ(s.runs()[0].ended_at_s, 101);
  fs::remove_all(dir);
}

// Replay holds nothing: it fails whole on a full disk and leaves the store as it was.
TEST(StoreFullDisk, WithoutHoldingACommitOnAFullDiskFailsAndStoresNothing) {
  draftlab::testing::FullDiskVfs::install();
  const fs::path dir = scratch_folder("full-replay");
  const std::string path = (dir / "field.db").string();
  auto s = Store::open(path);
  const auto run = s.begin_run(s.begin_session("replay", "", 0), treatment());
  draftlab::testing::FullDiskVfs::set_full(dir.string());
  for (int i = 1; i <= 20; ++i) s.append_reading(run, i, i, "gross", "x");
  EXPECT_THROW(s.commit(), std::runtime_error);
  draftlab::testing::FullDiskVfs::set_full("");
  EXPECT_TRUE(s.runs().empty());
  fs::remove_all(dir);
}

// A long outage: what is held goes, with the store, into a rescue copy on another disk.
TEST(StoreFullDisk, ARescueCopyHoldsTheStoreAndTheWritesTheFullDiskRefused) {
  draftlab::testing::FullDiskVfs::install();
  const fs::path dir = scratch_folder("full-rescue");
  const fs::path elsewhere = scratch_folder("full-rescue-cwd");
  const std::string path = (dir / "field.db").string();
  auto s = Store::open(path);
  s.hold_writes_when_full(true);
  const auto run = s.begin_run(s.begin_session("field", "", 0), treatment());
  s.append_reading(run, 0, 0.5, "gross", "x");
  ASSERT_TRUE(s.try_commit());
  draftlab::testing::FullDiskVfs::set_full(dir.string());
  for (int i = 1; i <= 30; ++i) s.append_reading(run, i, 0.5 + i, "gross", "x");
  s.end_run(run, 31);
  EXPECT_FALSE(s.try_commit());
  const fs::path cwd = fs::current_path();
  fs::current_path(elsewhere);  // beside the store is the full disk: the working folder is next
  const std::string rescued = s.rescue();
  fs::current_path(cwd);
  draftlab::testing::FullDiskVfs::set_full("");
  EXPECT_EQ(fs::path(rescued).parent_path(), elsewhere) << rescued;
  const auto copy = Store::open_read_only(rescued);
  ASSERT_EQ(copy.readings(run).size(), 31u);
  EXPECT_EQ(copy.runs()[0].ended_at_s, 31);
  fs::remove_all(dir);
  fs::remove_all(elsewhere);
}

// A reader of a store from an older draftlab upgrades it first when it can be written (the
// one write a reader makes), and says why not when it cannot.
TEST(StoreOpening, AReaderUpgradesAnOlderStoreOrSaysWhyItCannot) {
  const fs::path dir = scratch_folder("old-reader");
  const std::string path = (dir / "old.db").string();
  {
    auto old = Store::create_at_version(path, 2);
    old.begin_session("old", "", 0);
    old.commit();
  }
  const std::string frozen = (dir / "frozen.db").string();
  fs::copy_file(path, frozen);
  EXPECT_EQ(Store::open_read_only(path).schema_version(), kSchemaVersion);
  fs::permissions(frozen, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  EXPECT_EQ(in_child(
                [&] {
                  const std::string m = message_of([&] { Store::open_read_only(frozen); });
                  std::fprintf(stderr, "old read-only store: %s\n", m.c_str());
                  return m.find("schema version 2 is older") != std::string::npos ? 0 : 1;
                },
                true),
            0);
  fs::remove_all(dir);
}

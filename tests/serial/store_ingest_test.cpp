// StoreIngest through a full disk and past the outage limit, on the real store with SQLite's
// writes failing (tests/support/full_disk_vfs.hpp).
#include "draftlab/serial/store_ingest.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "draftlab/msi/format.hpp"
#include "full_disk_vfs.hpp"

using namespace draftlab;
using draftlab::testing::FullDiskVfs;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

fs::path folder(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("draftlab-ingest-" + tag + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void feed_lines(serial::StoreIngest& ingest, int from, int to) {
  std::string bytes;
  char line[32];
  for (int i = from; i <= to; ++i) {
    std::snprintf(line, sizeof line, "%7.2f kN GROSS\r\n", i / 100.0);
    bytes += line;
  }
  ingest.feed(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), std::chrono::system_clock::now());
}

}  // namespace

// Before: the first commit on a full disk threw, the logger exited 1 with its run open, and
// what the transaction held was gone. Now a short outage is ridden out; a long one ends
// logging with everything in a named rescue copy.
TEST(StoreIngestFullDisk, ShortOutagesLoseNothingAndALongOneEndsWithARescueCopy) {
  FullDiskVfs::install();
  const fs::path dir = folder("disk");
  const fs::path elsewhere = folder("other-disk");
  auto store = store::Store::open((dir / "field.db").string());
  const auto session = store.begin_session("test", "", 0);
  serial::StoreIngest ingest(store, session, msi::make_format("string1"));
  ingest.set_disk_outage_limit(std::chrono::duration<double>(0.3));
  store::RunInfo info;
  info.block = 1;
  info.speed_kph = 3;
  info.rake_deg = 45;
  info.depth_cm = 20;
  const auto run = ingest.begin_run(info);
  feed_lines(ingest, 0, 10);  // the first line of a stream is dropped as a possible fragment
  ingest.commit();

  FullDiskVfs::set_full(dir.string());
  feed_lines(ingest, 11, 40);
  EXPECT_NO_THROW(ingest.commit());
  EXPECT_NE(ingest.warning().find("DISK FULL"), std::string::npos) << ingest.warning();
  EXPECT_NE(ingest.warning().find("30 readings held"), std::string::npos) << ingest.warning();
  FullDiskVfs::set_full("");
  EXPECT_NO_THROW(ingest.commit());
  EXPECT_EQ(ingest.warning(), "");
  EXPECT_EQ(store.readings(run).size(), 40u);

  FullDiskVfs::set_full(dir.string());
  feed_lines(ingest, 41, 60);
  EXPECT_NO_THROW(ingest.commit());
  std::this_thread::sleep_for(400ms);  // past the 0.3 s limit
  feed_lines(ingest, 61, 70);
  EXPECT_THROW(ingest.commit(), std::runtime_error);
  ASSERT_TRUE(ingest.problem());
  EXPECT_NE(ingest.problem()->find("failed for"), std::string::npos) << *ingest.problem();
  EXPECT_NE(ingest.problem()->find("disk full"), std::string::npos) << *ingest.problem();
  ingest.end_run(std::chrono::system_clock::now());
  const fs::path cwd = fs::current_path();
  fs::current_path(elsewhere);
  const auto message = ingest.settle();
  fs::current_path(cwd);
  FullDiskVfs::set_full("");
  ASSERT_TRUE(message);
  const auto at = message->find("rescued to ");
  ASSERT_NE(at, std::string::npos) << *message;
  const std::string copy_path = message->substr(at + 11, message->find(",", at) - at - 11);
  EXPECT_EQ(fs::path(copy_path).parent_path(), elsewhere) << *message;
  const auto copy = store::Store::open_read_only(copy_path);
  const auto readings = copy.readings(run);
  ASSERT_EQ(readings.size(), 70u);
  for (std::size_t i = 0; i < readings.size(); ++i) EXPECT_DOUBLE_EQ(readings[i].kN, (i + 1) / 100.0);
  ASSERT_EQ(copy.runs().size(), 1u);
  EXPECT_TRUE(copy.runs()[0].ended_at_s.has_value());
  fs::remove_all(dir);
  fs::remove_all(elsewhere);
}

// The session the caller opened is committed before writes are held: held writes of its runs
// retried after an outage must find it (a foreign key), not a session rolled back with them.
TEST(StoreIngestFullDisk, TheSessionIsDurableBeforeAnyWriteIsHeld) {
  const fs::path dir = folder("session");
  const std::string path = (dir / "field.db").string();
  auto store = store::Store::open(path);
  const auto session = store.begin_session("test", "", 0);
  serial::StoreIngest ingest(store, session, msi::make_format("string1"));
  EXPECT_EQ(store::Store::open_read_only(path).sessions().size(), 1u);
  fs::remove_all(dir);
}

// A write error that is not ENOSPC (an exceeded quota, SQLITE_IOERR_WRITE) is ridden out the
// same way, and named as such on the status line.
TEST(StoreIngestFullDisk, AWriteErrorIsHeldAndRetriedLikeAFullDisk) {
  FullDiskVfs::install();
  const fs::path dir = folder("ioerr");
  auto store = store::Store::open((dir / "field.db").string());
  serial::StoreIngest ingest(store, store.begin_session("test", "", 0), msi::make_format("string1"));
  store::RunInfo info;
  info.kind = "rolling";
  const auto run = ingest.begin_run(info);
  FullDiskVfs::set_full(dir.string(), SQLITE_IOERR_WRITE);
  feed_lines(ingest, 0, 20);
  EXPECT_NO_THROW(ingest.commit());
  EXPECT_NE(ingest.warning().find("STORE WRITE ERROR"), std::string::npos) << ingest.warning();
  FullDiskVfs::set_full("");
  EXPECT_NO_THROW(ingest.commit());
  EXPECT_EQ(store.readings(run).size(), 20u);
  EXPECT_FALSE(ingest.problem());
  fs::remove_all(dir);
}

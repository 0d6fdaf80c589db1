// Opening stores from the command line as a user has them: on a read-only archive or USB
// stick, and the wrong file given as the store.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "child.hpp"
#include "run_process.hpp"

using draftlab::testing::ProcessResult;
using draftlab::testing::run_process;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  // Under /tmp, which the unprivileged user below can reach.
  const fs::path d = fs::temp_directory_path() / ("draftlab-cli-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// As user nobody when the tests run as root: root ignores file modes, so a read-only folder
// would not be one for it.
ProcessResult run_unprivileged(const std::vector<std::string>& args) {
  if (geteuid() != 0) return run_process(DRAFTLAB_EXE, args);
  std::vector<std::string> full = {"--reuid=65534", "--regid=65534", "--clear-groups", DRAFTLAB_EXE};
  full.insert(full.end(), args.begin(), args.end());
  return run_process("/usr/bin/setpriv", full);
}

}  // namespace

// Before: "draftlab runs" on a store in a read-only folder failed with exit 1 ("attempt to
// write a readonly database"): WAL mode wants its -shm file beside the store.
TEST(CliStore, AStoreOnReadOnlyMediaCanBeListedAndExported) {
  const fs::path dir = scratch("readonly");
  const fs::path archive = dir / "archive";
  ASSERT_EQ(run_process(MSI_SIM_EXE, {"--profile", std::string(DRAFTLAB_SOURCE_DIR) + "/firmware-sim/profiles/example.json",
                                      "--out", (dir / "capture").string()})
                .exit_status,
            0);
  fs::create_directories(archive);
  const std::string db = (archive / "field.db").string();
  const auto stored = run_process(DRAFTLAB_EXE, {"replay", "--db", db, "--manifest", (dir / "capture" / "manifest.csv").string()});
  ASSERT_EQ(stored.exit_status, 0) << stored.err;
  fs::remove(db + ".lock");
  const auto ro = fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read;
  const auto rx = ro | fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec;
  fs::permissions(db, ro);
  fs::permissions(archive, rx);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  fs::permissions(out, fs::perms::all);

  const auto listing = run_unprivileged({"runs", "--db", db});
  EXPECT_EQ(listing.exit_status, 0) << listing.err;
  EXPECT_NE(listing.out.find("run "), std::string::npos) << listing.out;
  const auto exported = run_unprivileged({"export", "--db", db, "--csv", (out / "readings.csv").string(), "--readings"});
  EXPECT_EQ(exported.exit_status, 0) << exported.err;
  EXPECT_TRUE(fs::exists(out / "readings.csv"));
  // Writing into it is refused as the user's matter, naming the store.
  const auto edit = run_unprivileged({"runs", "--db", db, "--edit", "1", "--set", "note=x", "--reason", "test"});
  EXPECT_EQ(edit.exit_status, 2) << edit.err;
  EXPECT_NE(edit.err.find(db), std::string::npos) << edit.err;
  EXPECT_EQ(fs::directory_iterator(archive)->path(), fs::path(db));  // nothing written beside it
  fs::permissions(archive, fs::perms::owner_all);
  fs::remove_all(dir);
}

// Before: a CSV given as --db was exit 1, "file is not a database" from SQLite's depths; now
// it is the user's mistake, exit 2, naming the file.
TEST(CliStore, AFileThatIsNotAStoreIsBadInputNamingIt) {
  const fs::path dir = scratch("notdb");
  const std::string csv = (dir / "measured.csv").string();
  std::ofstream(csv) << "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm\n1,3,45,15,0.8\n";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"runs", "--db", csv}, {"export", "--db", csv, "--csv", (dir / "x.csv").string()}}) {
    const auto r = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(r.exit_status, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(csv + ": not a draftlab store"), std::string::npos) << args[0] << ": " << r.err;
  }
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm");  // untouched
  fs::remove_all(dir);
}

namespace {

long stored_runs(const std::string& db) {
  const auto r = run_process(DRAFTLAB_EXE, {"runs", "--db", db});
  long n = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) n += !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]));
  return n;
}

}  // namespace

// A replay is all or nothing: ended by SIGINT, SIGTERM or SIGHUP (a closed terminal) it stores
// nothing, and the writer lock dies with it, so the next writer gets in at once.
TEST(CliStore, AReplayEndedBySignalStoresNothingAndFreesTheStore) {
  const fs::path dir = scratch("replay-signal");
  const std::string profile = std::string(DRAFTLAB_SOURCE_DIR) + "/firmware-sim/profiles/example.json";
  const std::string db = (dir / "field.db").string();
  ASSERT_EQ(run_process(MSI_SIM_EXE, {"--profile", profile, "--out", (dir / "a").string()}).exit_status, 0);
  ASSERT_EQ(run_process(MSI_SIM_EXE, {"--profile", profile, "--seed", "8", "--out", (dir / "b").string()}).exit_status, 0);
  ASSERT_EQ(run_process(DRAFTLAB_EXE, {"replay", "--db", db, "--manifest", (dir / "a" / "manifest.csv").string()})
                .exit_status,
            0);
  const long before = stored_runs(db);
  ASSERT_EQ(before, 3);  // the example profile's rolling run and two runs
  for (const int signo : {SIGINT, SIGTERM, SIGHUP}) {
    // Realtime: the example's 80 s of streams are still being fed when the signal comes.
    draftlab::testing::Child replay(DRAFTLAB_EXE, {"replay", "--db", db, "--manifest",
                                                   (dir / "b" / "manifest.csv").string(), "--rate", "realtime"});
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    replay.signal(signo);
    EXPECT_EQ(replay.wait(std::chrono::seconds(10)), 128 + signo) << replay.err();
    EXPECT_EQ(stored_runs(db), before) << "signal " << signo;
  }
  const auto again = run_process(DRAFTLAB_EXE, {"replay", "--db", db, "--manifest", (dir / "b" / "manifest.csv").string()});
  EXPECT_EQ(again.exit_status, 0) << again.err;
  EXPECT_EQ(stored_runs(db), before + 3);
  fs::remove_all(dir);
}

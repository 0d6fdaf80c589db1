// draftlab log and draftlab ports through the binary: bad input is a clear error naming the
// option, exit status 2, and nothing is written to the store.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "pty_fixture.hpp"
#include "run_process.hpp"
#include "scratch.hpp"

using draftlab::testing::run_process;
namespace fs = std::filesystem;

namespace {
using draftlab::testing::Pty;

const std::vector<std::string> kTags = {"--block", "1", "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "20"};

std::vector<std::string> log_args(const std::string& db, const std::string& port, std::vector<std::string> extra) {
  std::vector<std::string> args = {"log", "--db", db, "--port", port, "--duration", "0.2", "--status", "never"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

fs::path fresh_db(const std::string& tag) { return draftlab::testing::fresh_database("log_bad_input", tag); }
}  // namespace

TEST(LogCli, PortThatDoesNotExistIsExit2NamingThePortAndCreatesNoStore) {
  const fs::path db = fresh_db("missing");
  auto r = run_process(DRAFTLAB_EXE, log_args(db.string(), "/dev/serial/by-id/usb-none-if00", kTags));
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--port"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such port"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(db));
}

TEST(LogCli, BusyPortIsExit2) {
  Pty pty;
  // Another logger holds the port: the same exclusive lock draftlab takes.
  const int holder = ::open(pty.name.c_str(), O_RDONLY | O_NOCTTY);
  ASSERT_GE(holder, 0);
  ASSERT_EQ(::flock(holder, LOCK_EX | LOCK_NB), 0);
  const fs::path db = fresh_db("busy");
  auto r = run_process(DRAFTLAB_EXE, log_args(db.string(), pty.name, kTags));
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("busy"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(db));
  ::close(holder);
}

TEST(LogCli, MissingTagIsExit2NamingIt) {
  Pty pty;
  const fs::path db = fresh_db("tag");
  auto r = run_process(DRAFTLAB_EXE, log_args(db.string(), pty.name, {"--block", "1", "--speed-kph", "3", "--rake-deg", "45"}));
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("--depth-cm"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(db));
}

TEST(LogCli, OutOfRangeTagsAreExit2NamingTheOption) {
  Pty pty;
  const fs::path db = fresh_db("range");
  struct Case {
    std::vector<std::string> args;
    std::string option;
  };
  // Ranges from core's validate(): rake in (0, 90], depth in (0, 100], speed in [0, 40];
  // a run also needs a speed above 0 and a positive whole block.
  const std::vector<Case> cases = {
      {{"--block", "1", "--speed-kph", "3", "--rake-deg", "95", "--depth-cm", "20"}, "--rake-deg"},
      {{"--block", "1", "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "-2"}, "--depth-cm"},
      {{"--block", "1", "--speed-kph", "0", "--rake-deg", "45", "--depth-cm", "20"}, "--speed-kph"},
      {{"--block", "1.5", "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "20"}, "--block"},
      {{"--block", "1", "--speed-kph", "fast", "--rake-deg", "45", "--depth-cm", "20"}, "--speed-kph"},
      {{"--block", "1", "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "20", "--kind", "dry"}, "--kind"},
      {{"--block", "1", "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "20", "--baud", "9601"}, "--baud"},
      {{"--block", "1", "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "20", "--frame", "8Q1"}, "--frame"},
      {{"--block", "1", "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "20", "--commit-ms", "1000"}, "--commit-ms"},
  };
  for (const auto& c : cases) {
    auto r = run_process(DRAFTLAB_EXE, log_args(db.string(), pty.name, c.args));
    EXPECT_EQ(r.exit_status, 2) << c.option << ": " << r.err;
    EXPECT_NE(r.err.find(c.option), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(db));
}

TEST(LogCli, MissingDbOrPortIsExit2) {
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"log", "--port", "/dev/null"}).exit_status, 2);
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"log", "--db", "/tmp/x.db"}).exit_status, 2);
}

// Whatever this machine has: a table, none, or (no sysfs, as in a container) why none can be listed.
TEST(PortsCli, ListsWithAHeaderOrSaysThereAreNone) {
  auto r = run_process(DRAFTLAB_EXE, {"ports"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(r.out.rfind("path", 0) == 0 || r.err.find("no serial ports") != std::string::npos ||
              r.err.find("cannot list serial ports") != std::string::npos)
      << r.out << r.err;
}

// Where sysfs's tty list cannot be read (a bare chroot), ports says why and exits 0; before, it
// ended with libserialport's error, exit 1.
TEST(PortsCli, WithoutSysfsSaysWhyAndExitsCleanly) {
  setenv("DRAFTLAB_SYS_CLASS_TTY", "/nonexistent/sys/class/tty", 1);
  auto r = run_process(DRAFTLAB_EXE, {"ports"});
  unsetenv("DRAFTLAB_SYS_CLASS_TTY");
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("cannot list serial ports: /nonexistent/sys/class/tty cannot be read"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--port"), std::string::npos) << r.err;
}

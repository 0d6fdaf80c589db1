// The logger loop on a pty with a fake Ingest: lines flow, silence is a dropout, the device
// vanishing (the pty's master closing) is an event, and the logger reopens the same path,
// now a link to a new pty, as a by-id link follows a renumbered USB adapter.
#include "draftlab/serial/logger.hpp"

#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <filesystem>
#include <functional>
#include <memory>

#include "pty_fixture.hpp"

using namespace draftlab::serial;
using draftlab::testing::Pty;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace asio = boost::asio;

namespace {

// Lines "R <value>" are readings, anything else is rejected; a partial line is dropped on reopen.
class FakeIngest : public Ingest {
 public:
  std::vector<LineOutcome> feed(const std::uint8_t* data, std::size_t size, SystemTime) override {
    std::vector<LineOutcome> out;
    for (std::size_t i = 0; i < size; ++i) {
      const char c = static_cast<char>(data[i]);
      if (c != '\n') {
        partial += c;
        continue;
      }
      if (partial.rfind("R ", 0) == 0) {
        out.push_back({false, std::stod(partial.substr(2)), "GROSS"});
        values.push_back(out.back().value);
      } else {
        out.push_back({true, 0.0, ""});
      }
      partial.clear();
    }
    return out;
  }
  void reopened(SystemTime) override {
    partial.clear();
    ++reopens;
  }
  void record(const WatchdogEvent& e, SystemTime, SystemTime) override { events.push_back(e.kind); }
  void commit() override { ++commits; }

  std::string partial;
  std::vector<double> values;
  std::vector<EventKind> events;
  int commits = 0, reopens = 0;
};

void write_line(int fd, const std::string& line) {
  const std::string s = line + "\n";
  ASSERT_EQ(::write(fd, s.data(), s.size()), static_cast<ssize_t>(s.size()));
}

long count(const std::vector<EventKind>& v, EventKind k) { return std::count(v.begin(), v.end(), k); }

}  // namespace

TEST(Logger, ReadsLinesDetectsSilenceAndReopensAVanishedDeviceBySamePath) {
  const fs::path dir = fs::temp_directory_path() / ("draftlab-logger-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path link = dir / "usb-MSI_8000-if00";
  auto first = std::make_unique<Pty>();
  fs::create_symlink(first->name, link);

  asio::io_context io;
  FakeIngest ingest;
  LoggerOptions options;
  options.path = link.string();
  options.watchdog.line_interval = 20ms;
  options.watchdog.dropout_factor = 5.0;  // dropout after 100 ms of silence
  options.commit_interval = 50ms;
  options.tick = 10ms;
  options.backoff_initial = 20ms;
  options.handle_signals = false;
  Logger logger(io, options, ingest, open_port(link.string(), options.line));
  logger.start();

  // The script the "device" follows, one step per 20 ms tick of a timer on the same loop.
  std::unique_ptr<Pty> second;
  int step = 0;
  asio::steady_timer device(io);
  std::function<void()> tick = [&] {
    // The new device speaks only once the logger has reopened it: open_port drops what was
    // buffered before, as it should (stale bytes would get wrong arrival times).
    if (step < 39 || ingest.reopens > 0) ++step;
    if (step <= 10) write_line(first->master, "R " + std::to_string(step));         // lines 1..10
    else if (step == 11) write_line(first->master, "garbage ----");                // one rejected
    else if (step <= 20) {}                                                          // 180 ms silence
    else if (step == 21) write_line(first->master, "R 11");
    else if (step == 22) {
      ::write(first->master, "R 9", 3);  // a partial line, then the device goes away
      // The by-id link goes first, as udev removes it on unplug: once the pty closes its
      // number is free, and a concurrent test's new pty may take it; a link still naming it
      // would have this logger open and lock another process's device.
      fs::remove(link);
      first->close();
    } else if (step == 30) {
      second = std::make_unique<Pty>();  // comes back under a new name; the link follows
      fs::create_symlink(second->name, link);
    } else if (step >= 40 && step < 50) {
      if (second) write_line(second->master, "R " + std::to_string(step - 28));  // 12..21
    } else if (step == 55) {
      logger.stop(StopReason::requested);
      return;
    }
    device.expires_after(20ms);
    device.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) tick();
    });
  };
  tick();
  io.run_for(10s);

  ASSERT_EQ(logger.stop_reason(), StopReason::requested);
  std::vector<double> expected;
  for (int v = 1; v <= 21; ++v) expected.push_back(v);  // the partial "R 9" never became a reading
  EXPECT_EQ(ingest.values, expected);
  EXPECT_EQ(logger.readings(), 21);
  EXPECT_EQ(logger.rejected(), 1);
  EXPECT_GE(count(ingest.events, EventKind::dropout), 1);  // the 180 ms silence, at least
  EXPECT_EQ(count(ingest.events, EventKind::device_vanished), 1);
  EXPECT_EQ(count(ingest.events, EventKind::device_back), 1);
  EXPECT_EQ(ingest.reopens, 1);
  // Commits every <= 50 ms over about 1.1 s, plus the one at the vanishing and the last.
  EXPECT_GE(ingest.commits, 10);
  fs::remove_all(dir);
}

TEST(Logger, StopsAfterTheDurationWithAFinalCommit) {
  Pty pty;
  asio::io_context io;
  FakeIngest ingest;
  LoggerOptions options;
  options.path = pty.name;
  options.duration = 100ms;
  options.commit_interval = 1000ms;  // longer than the run: only the final commit happens
  options.handle_signals = false;
  Logger logger(io, options, ingest, open_port(pty.name, options.line));
  logger.start();
  write_line(pty.master, "R 1.5");
  io.run_for(5s);
  EXPECT_EQ(logger.stop_reason(), StopReason::duration);
  EXPECT_EQ(ingest.values, std::vector<double>{1.5});
  EXPECT_EQ(ingest.commits, 1);
}

// An Ingest that cannot go on (the store lost, a long disk outage) stops the logger, and the
// reason is kept for the caller to report.
TEST(Logger, AFailingCommitStopsTheLoggerWithItsReason) {
  struct Failing : FakeIngest {
    void commit() override {
      if (++commits >= 3) throw std::runtime_error("the store is gone");
    }
  } ingest;
  Pty pty;
  asio::io_context io;
  LoggerOptions options;
  options.path = pty.name;
  options.commit_interval = 20ms;
  options.handle_signals = false;
  Logger logger(io, options, ingest, open_port(pty.name, options.line));
  logger.start();
  io.run_for(5s);
  EXPECT_EQ(logger.stop_reason(), StopReason::failed);
  EXPECT_EQ(logger.failure(), "the store is gone");
  EXPECT_EQ(ingest.commits, 4);  // and stop()'s final commit is tried once, without recursing
}

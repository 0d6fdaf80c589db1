#pragma once
// The live logger: one Boost.Asio io_context drives the port read, the watchdog tick, the
// commit pacing, the optional stop-after timer and SIGINT/SIGTERM/SIGHUP (a closed terminal or
// a dropped SSH session ends the run as Ctrl-C does). What the bytes mean and
// where they go is the Ingest's business (daq/msi + daq/store in the CLI, a fake in tests),
// the way libsigrok keeps transport, protocol parser and driver glue apart.
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/serial/line_settings.hpp"
#include "draftlab/serial/port.hpp"
#include "draftlab/serial/watchdog.hpp"

namespace draftlab::serial {

using SystemTime = std::chrono::system_clock::time_point;

// What the parser made of one complete line: a reading (value and mode) or a rejected line.
// garbage is false for a line refused only because it may be a fragment (the first after an
// open): it is not evidence of a broken link.
struct LineOutcome {
  bool rejected = false;
  double value = 0.0;
  std::string mode;
  bool garbage = true;
};

class Ingest {
 public:
  virtual ~Ingest() = default;
  // Bytes as they came off the port, with their arrival time; returns the lines they completed.
  virtual std::vector<LineOutcome> feed(const std::uint8_t* data, std::size_t size, SystemTime received_at) = 0;
  // The port was reopened: whatever partial line was buffered belongs to the old connection.
  virtual void reopened(SystemTime at) = 0;
  virtual void record(const WatchdogEvent& event, SystemTime at, SystemTime since) = 0;
  // Make everything fed so far durable. Throws when logging cannot go on (the store lost, a
  // long disk outage): the logger then stops with StopReason::failed.
  virtual void commit() = 0;
};

enum class StopReason { none, duration, signal, requested, failed };

struct LoggerOptions {
  std::string path;  // reopened by this path after the device vanishes
  LineSettings line;
  WatchdogConfig watchdog;
  Millis commit_interval{250};
  Millis tick{50};
  std::optional<SteadyClock::duration> duration;
  Millis backoff_initial{100};
  Millis backoff_max{2000};
  Millis status_every{250};
  std::function<void()> on_status;  // called every status_every while logging
  std::function<void()> on_stop;    // called once when the loop stops, for the caller's own work
  bool handle_signals = true;
};

class Logger {
 public:
  // port: the first open, done by the caller so a missing or busy port is reported before
  // anything is stored.
  Logger(boost::asio::io_context& io, LoggerOptions options, Ingest& ingest, OpenPort port);
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;

  void start();
  // Ends the loop: timers cancelled, port closed, a last commit. io.run() then returns.
  void stop(StopReason reason);
  StopReason stop_reason() const { return stop_reason_; }
  int stop_signal() const { return stop_signal_; }
  // With StopReason::failed: what the Ingest's commit threw.
  const std::string& failure() const { return failure_; }

  const Watchdog& watchdog() const { return watchdog_; }
  long readings() const { return readings_; }
  long rejected() const { return rejected_; }
  std::optional<double> last_value() const { return last_value_; }
  // Emits an event from outside (an operator's note) through the same path.
  void record_event(const WatchdogEvent& event);

 private:
  void read_more();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void vanished(const std::string& why);
  void schedule_reopen();
  void try_reopen();
  void schedule_tick();
  void schedule_commit(SteadyClock::duration delay);
  void schedule_status();
  void commit_now();
  void publish(const std::vector<WatchdogEvent>& events);
  SystemTime to_system(SteadyTime t) const;

  boost::asio::io_context& io_;
  LoggerOptions options_;
  Ingest& ingest_;
  boost::asio::posix::stream_descriptor port_;
  boost::asio::steady_timer tick_timer_, commit_timer_, reopen_timer_, duration_timer_, status_timer_;
  boost::asio::signal_set signals_;
  std::array<std::uint8_t, 4096> buffer_{};
  Watchdog watchdog_;
  Backoff backoff_;
  CommitPacer pacer_;
  bool stopped_ = false;
  StopReason stop_reason_ = StopReason::none;
  int stop_signal_ = 0;
  long readings_ = 0, rejected_ = 0;
  std::optional<double> last_value_;
  std::string last_reopen_error_;
  std::string failure_;
};

}  // namespace draftlab::serial

#pragma once
// The link watchdog, as pure logic driven by the times it is given, so every rule can be
// tested without a clock or a port. The MSI line carries no status flag (msi-protocol.md
// 1.4, 4.2): a lost radio link may show as silence, a repeated last value or garbage lines,
// and the reader has to tell each from the stream itself.
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace draftlab::serial {

using SteadyClock = std::chrono::steady_clock;
using SteadyTime = SteadyClock::time_point;
using Millis = std::chrono::milliseconds;

struct WatchdogConfig {
  // The instrument's line interval; nullopt learns it from recent lines as their time span
  // over their count, which clumped delivery (several lines in one read) does not fool.
  std::optional<Millis> line_interval;
  // Until a rate is known, silence is judged against this interval (MSI continuous mode
  // with rAtE = 1 s, the slowest setting a field rig would plausibly use).
  Millis fallback_interval{1000};
  double dropout_factor = 5.0;  // silence > factor x interval is a dropout ...
  // ... but never less than this: a USB adapter's latency timer (16 ms on FTDI,
  // msi-protocol.md 4.1) and a busy laptop delay lines without the link being lost.
  Millis min_dropout{100};
  Millis frozen_after{3000};    // identical readings for longer than this are a frozen value
  int garbage_lines = 3;        // this many rejected lines ...
  Millis garbage_window{1000};  // ... within this window are a garbage burst
};

enum class EventKind {
  dropout,         // silence began (at `since`); detected at `at`
  dropout_end,     // a line arrived again; since..at is the gap
  frozen,          // identical readings since `since`
  frozen_end,      // the value changed again
  garbage_burst,   // `count` rejected lines within the window, starting at `since`
  garbage_end,     // no rejected line for a window; `count` rejected in the burst
  device_vanished, // the port closed under us (unplugged, renumbered, powered off)
  device_back,     // reopened by the same path; since..at is the gap
  note,            // the operator's note
};

const char* event_name(EventKind kind);

struct WatchdogEvent {
  EventKind kind;
  SteadyTime at;     // when it was detected
  SteadyTime since;  // when the condition began
  long count = 0;    // lines involved, where that means something
  std::string detail;
};

class Watchdog {
 public:
  explicit Watchdog(WatchdogConfig config);

  // The port (re)opened at `now`: silence is measured from here until the first line.
  void start(SteadyTime now);
  std::vector<WatchdogEvent> on_reading(SteadyTime at, double value, const std::string& mode);
  std::vector<WatchdogEvent> on_rejected(SteadyTime at);
  // Called by a timer; detects silence and the end of garbage bursts.
  std::vector<WatchdogEvent> on_tick(SteadyTime now);
  std::vector<WatchdogEvent> on_vanished(SteadyTime now, const std::string& detail);
  std::vector<WatchdogEvent> on_back(SteadyTime now, const std::string& detail);

  // The interval silence is judged against: configured, learned, or the fallback.
  Millis line_interval() const;
  Millis dropout_threshold() const;
  bool connected() const { return connected_; }
  long dropouts() const { return dropouts_; }
  long frozen_events() const { return frozen_events_; }
  long garbage_bursts() const { return garbage_bursts_; }
  long vanishings() const { return vanishings_; }

 private:
  std::vector<WatchdogEvent> on_line(SteadyTime at);

  WatchdogConfig config_;
  bool connected_ = false;
  std::optional<SteadyTime> last_line_;
  SteadyTime silence_since_{};
  bool in_dropout_ = false;
  std::deque<SteadyTime> line_times_;  // recent arrivals since the last gap, for the learned interval
  // Frozen-value state: the current streak of identical readings.
  std::optional<double> streak_value_;
  std::string streak_mode_;
  SteadyTime streak_since_{};
  long streak_count_ = 0;
  bool in_frozen_ = false;
  // Garbage state.
  std::deque<SteadyTime> recent_rejects_;
  bool in_burst_ = false;
  SteadyTime burst_since_{};
  SteadyTime last_reject_{};
  long burst_count_ = 0;
  std::optional<SteadyTime> vanished_at_;
  long dropouts_ = 0, frozen_events_ = 0, garbage_bursts_ = 0, vanishings_ = 0;
};

// Exponential back-off for reopening a vanished device: initial, x2 each failure, capped.
class Backoff {
 public:
  Backoff(Millis initial = Millis{100}, Millis max = Millis{5000}) : initial_(initial), max_(max), next_(initial) {}
  Millis next();
  void reset() { next_ = initial_; }

 private:
  Millis initial_, max_, next_;
};

// When to start the next commit so that a reading is durable at most `interval` after it
// arrived: a commit killed half way is lost with everything since the previous one, so
// commits start early by twice the slowest recent commit (a late fsync is what loses data).
class CommitPacer {
 public:
  explicit CommitPacer(Millis interval) : interval_(interval) {}
  void took(SteadyClock::duration commit_time);
  // Delay from the start of the commit just done to the start of the next.
  SteadyClock::duration next_delay() const;
  Millis interval() const { return interval_; }

 private:
  Millis interval_;
  std::deque<SteadyClock::duration> recent_;
};

}  // namespace draftlab::serial

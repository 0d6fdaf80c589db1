#pragma once
// Watches accepted readings in time for what the line format cannot show: silence
// (a dropout) and a frozen value. The MSI string carries no status flag, so a radio link that
// holds the last value looks like a steady load; a real draft signal always has noise, so a
// value repeated exactly for longer than `frozen_after_s` is taken as stale (msi-protocol.md 4.2).
// Pure: the caller supplies arrival times.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "draftlab/msi/reading.hpp"

namespace draftlab::msi {

struct TimedReading {
  Reading reading;
  double received_at_s = 0.0;  // seconds since the epoch, UTC
};

struct MonitorEvent {
  enum class Kind { dropout, frozen };
  Kind kind = Kind::dropout;
  double at_s = 0.0;         // when it began
  double duration_s = 0.0;
  std::uint64_t count = 0;   // frozen: readings dropped as stale
  std::string detail;
};
std::string to_string(MonitorEvent::Kind kind);

struct MonitorOptions {
  double dropout_after_s = 2.0;  // a gap between readings longer than this is a dropout
  double frozen_after_s = 2.0;   // identical values for at least this long are stale; 0 disables
};

class StreamMonitor {
 public:
  using ReadingSink = std::function<void(TimedReading&&)>;
  using EventSink = std::function<void(MonitorEvent&&)>;
  StreamMonitor(MonitorOptions options, ReadingSink on_reading, EventSink on_event);

  // Readings that repeat the previous value are held back until the repeat ends or lasts
  // long enough to be called frozen; every other reading passes straight through.
  void push(TimedReading reading);
  // End of stream: releases or drops what is held.
  void finish();
  // The stream restarted: a repeat across a restart is not a freeze.
  void restart();

 private:
  void settle(bool ended);
  MonitorOptions options_;
  ReadingSink on_reading_;
  EventSink on_event_;
  std::vector<TimedReading> held_;  // repeats of last_value_ not yet judged
  bool have_last_ = false;
  bool frozen_ = false;
  double last_kN_ = 0.0;
  double last_at_s_ = 0.0;
  double repeat_since_s_ = 0.0;
  std::uint64_t frozen_count_ = 0;
  double frozen_since_s_ = 0.0;
};

}  // namespace draftlab::msi

#pragma once
// The one stream-health policy, live and replayed: the watchdog's detectors (dropout, frozen
// value, garbage burst, watchdog.hpp) with WatchdogConfig's defaults, fed line by line the way
// the logger feeds them, and their events stored one way. Readings are flagged, never dropped:
// a frozen stretch stays stored with its events, and a summary leaves it out only when asked
// (runs::SummaryOptions::drop_frozen, `runs --drop-frozen`).
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "draftlab/serial/logger.hpp"
#include "draftlab/serial/store_ingest.hpp"
#include "draftlab/serial/watchdog.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::serial {

// One parsed line to the watchdog: a reading, or a rejected line that is evidence of a broken
// link (the first line after an open may be a fragment, and is not).
std::vector<WatchdogEvent> observe(Watchdog& watchdog, SteadyTime at, const LineOutcome& line);

// Epoch seconds as a steady time and back, for a stream whose arrival times are recorded: the
// watchdog only takes differences, so the mapping need only be exact and monotonic.
SteadyTime steady_at(double epoch_s);
double epoch_of(SteadyTime t);
SystemTime system_at(double epoch_s);

// A recorded stream (a capture with its arrival times) through the live path: bytes into the
// StoreIngest of an open run, lines into the watchdog, the timer ticks the logger would have
// run between arrivals, events stored as the live logger stores them. Nothing here commits.
class RecordedStream {
 public:
  RecordedStream(store::Store& store, store::Id run, std::unique_ptr<msi::LineFormat> format,
                 WatchdogConfig config = {}, Millis tick = Millis{50});
  void bytes(double at_s, std::string_view data);
  // The stream restarted (a reconnect): logged, and the pending fragment dropped.
  void restart(double at_s, const std::string& why);
  // The end of the recording: a pending fragment is a rejected line.
  void finish(double at_s);

  const msi::Counts& counts() const { return ingest_.counts(); }
  long stored_readings() const { return ingest_.run_readings(); }
  long frozen_events() const { return watchdog_.frozen_events(); }

 private:
  void ticks_until(double at_s);
  void publish(const std::vector<WatchdogEvent>& events);

  store::Store& store_;
  store::Id run_;
  StoreIngest ingest_;
  Watchdog watchdog_;
  Millis tick_;
  std::optional<SteadyTime> next_tick_;
};

}  // namespace draftlab::serial

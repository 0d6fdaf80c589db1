#include "draftlab/serial/stream_health.hpp"

namespace draftlab::serial {

std::vector<WatchdogEvent> observe(Watchdog& watchdog, SteadyTime at, const LineOutcome& line) {
  if (!line.rejected) return watchdog.on_reading(at, line.value, line.mode);
  if (line.garbage) return watchdog.on_rejected(at);
  return {};
}

SteadyTime steady_at(double epoch_s) {
  return SteadyTime(std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(epoch_s)));
}

double epoch_of(SteadyTime t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

SystemTime system_at(double epoch_s) {
  return SystemTime(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(epoch_s)));
}

RecordedStream::RecordedStream(store::Store& store, store::Id run, std::unique_ptr<msi::LineFormat> format,
                               WatchdogConfig config, Millis tick)
    : store_(store), run_(run), ingest_(store, StoreIngest::IntoRun{run}, std::move(format)), watchdog_(config),
      tick_(tick) {}

void RecordedStream::publish(const std::vector<WatchdogEvent>& events) {
  for (const auto& e : events) ingest_.record(e, system_at(epoch_of(e.at)), system_at(epoch_of(e.since)));
}

void RecordedStream::ticks_until(double at_s) {
  const SteadyTime at = steady_at(at_s);
  if (!next_tick_) {
    watchdog_.start(at);
    next_tick_ = at + tick_;
    return;
  }
  while (*next_tick_ <= at) {
    publish(watchdog_.on_tick(*next_tick_));
    *next_tick_ += tick_;
  }
}

void RecordedStream::bytes(double at_s, std::string_view data) {
  ticks_until(at_s);
  const auto* p = reinterpret_cast<const std::uint8_t*>(data.data());
  for (const LineOutcome& line : ingest_.feed(p, data.size(), system_at(at_s)))
    publish(observe(watchdog_, steady_at(at_s), line));
}

void RecordedStream::restart(double at_s, const std::string& why) {
  ticks_until(at_s);
  store_.append_event(run_, at_s, "reconnect", "", why);
  ingest_.reopened(system_at(at_s));
}

void RecordedStream::finish(double at_s) {
  ticks_until(at_s);
  ingest_.finish(system_at(at_s));
}

}  // namespace draftlab::serial

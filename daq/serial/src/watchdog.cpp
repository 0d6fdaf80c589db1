#include "draftlab/serial/watchdog.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace draftlab::serial {

namespace {
constexpr std::size_t kLinesRemembered = 32;
constexpr std::size_t kLinesBeforeLearned = 8;
constexpr std::size_t kCommitTimesRemembered = 8;

double seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string format_seconds(SteadyClock::duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", seconds(d));
  return buf;
}
}  // namespace

const char* event_name(EventKind kind) {
  switch (kind) {
    case EventKind::dropout: return "dropout";
    case EventKind::dropout_end: return "dropout_end";
    case EventKind::frozen: return "frozen";
    case EventKind::frozen_end: return "frozen_end";
    case EventKind::garbage_burst: return "garbage_burst";
    case EventKind::garbage_end: return "garbage_end";
    case EventKind::device_vanished: return "device_vanished";
    case EventKind::device_back: return "device_back";
    case EventKind::note: return "note";
  }
  return "unknown";
}

Watchdog::Watchdog(WatchdogConfig config) : config_(config) {}

void Watchdog::start(SteadyTime now) {
  connected_ = true;
  if (!last_line_ && !in_dropout_) silence_since_ = now;
}

Millis Watchdog::line_interval() const {
  if (config_.line_interval) return *config_.line_interval;
  if (line_times_.size() < kLinesBeforeLearned) return config_.fallback_interval;
  const auto span = line_times_.back() - line_times_.front();
  return std::max(Millis{1}, std::chrono::duration_cast<Millis>(span / static_cast<long>(line_times_.size() - 1)));
}

Millis Watchdog::dropout_threshold() const {
  const Millis scaled{static_cast<long>(std::ceil(config_.dropout_factor * static_cast<double>(line_interval().count())))};
  return std::max(scaled, config_.min_dropout);
}

std::vector<WatchdogEvent> Watchdog::on_line(SteadyTime at) {
  std::vector<WatchdogEvent> events;
  // A silence is not the rate: learning starts again after one.
  if (in_dropout_) line_times_.clear();
  line_times_.push_back(at);
  if (line_times_.size() > kLinesRemembered) line_times_.pop_front();
  if (in_dropout_) {
    in_dropout_ = false;
    events.push_back({EventKind::dropout_end, at, silence_since_, 0,
                      "line again after " + format_seconds(at - silence_since_) + " of silence"});
  }
  last_line_ = at;
  silence_since_ = at;
  return events;
}

std::vector<WatchdogEvent> Watchdog::on_reading(SteadyTime at, double value, const std::string& mode) {
  auto events = on_line(at);
  if (streak_value_ && *streak_value_ == value && streak_mode_ == mode) {
    ++streak_count_;
    if (!in_frozen_ && at - streak_since_ > config_.frozen_after) {
      in_frozen_ = true;
      ++frozen_events_;
      events.push_back({EventKind::frozen, at, streak_since_, streak_count_,
                        std::to_string(streak_count_) + " identical readings over " +
                            format_seconds(at - streak_since_)});
    }
    return events;
  }
  if (in_frozen_) {
    in_frozen_ = false;
    events.push_back({EventKind::frozen_end, at, streak_since_, streak_count_,
                      "value changed after " + std::to_string(streak_count_) + " identical readings over " +
                          format_seconds(at - streak_since_)});
  }
  streak_value_ = value;
  streak_mode_ = mode;
  streak_since_ = at;
  streak_count_ = 1;
  return events;
}

std::vector<WatchdogEvent> Watchdog::on_rejected(SteadyTime at) {
  auto events = on_line(at);
  last_reject_ = at;
  if (in_burst_) {
    ++burst_count_;
    return events;
  }
  recent_rejects_.push_back(at);
  while (!recent_rejects_.empty() && at - recent_rejects_.front() > config_.garbage_window)
    recent_rejects_.pop_front();
  if (static_cast<int>(recent_rejects_.size()) >= config_.garbage_lines) {
    in_burst_ = true;
    ++garbage_bursts_;
    burst_since_ = recent_rejects_.front();
    burst_count_ = static_cast<long>(recent_rejects_.size());
    recent_rejects_.clear();
    events.push_back({EventKind::garbage_burst, at, burst_since_, burst_count_,
                      std::to_string(burst_count_) + " rejected lines within " +
                          format_seconds(config_.garbage_window)});
  }
  return events;
}

std::vector<WatchdogEvent> Watchdog::on_tick(SteadyTime now) {
  std::vector<WatchdogEvent> events;
  if (connected_ && !in_dropout_ && now - silence_since_ > dropout_threshold()) {
    in_dropout_ = true;
    ++dropouts_;
    events.push_back({EventKind::dropout, now, silence_since_, 0,
                      "no line for " + format_seconds(now - silence_since_) + " (threshold " +
                          format_seconds(dropout_threshold()) + ")"});
  }
  if (in_burst_ && now - last_reject_ > config_.garbage_window) {
    in_burst_ = false;
    events.push_back({EventKind::garbage_end, now, burst_since_, burst_count_,
                      std::to_string(burst_count_) + " rejected lines over " +
                          format_seconds(last_reject_ - burst_since_)});
  }
  return events;
}

std::vector<WatchdogEvent> Watchdog::on_vanished(SteadyTime now, const std::string& detail) {
  connected_ = false;
  ++vanishings_;
  vanished_at_ = now;
  return {{EventKind::device_vanished, now, now, 0, detail}};
}

std::vector<WatchdogEvent> Watchdog::on_back(SteadyTime now, const std::string& detail) {
  const SteadyTime since = vanished_at_.value_or(now);
  vanished_at_.reset();
  start(now);
  // A gap while unplugged is the vanishing's own event; silence counts afresh from here.
  if (!in_dropout_) silence_since_ = now;
  return {{EventKind::device_back, now, since, 0, detail + " after " + format_seconds(now - since)}};
}

Millis Backoff::next() {
  const Millis current = next_;
  next_ = std::min(max_, next_ * 2);
  return current;
}

void CommitPacer::took(SteadyClock::duration commit_time) {
  recent_.push_back(commit_time);
  if (recent_.size() > kCommitTimesRemembered) recent_.pop_front();
}

SteadyClock::duration CommitPacer::next_delay() const {
  const auto interval = std::chrono::duration_cast<SteadyClock::duration>(interval_);
  if (recent_.empty()) return interval / 2;  // nothing timed yet: assume a slow disk
  SteadyClock::duration slowest{0};
  for (auto d : recent_) slowest = std::max(slowest, d);
  // Twice the slowest recent commit, so a commit up to twice as slow as any lately still
  // lands within the interval; at least 10 ms for timer lateness.
  const SteadyClock::duration margin = std::max<SteadyClock::duration>(2 * slowest, std::chrono::milliseconds{10});
  return std::max<SteadyClock::duration>(interval / 4, interval - margin);
}

}  // namespace draftlab::serial

#include "draftlab/msi/monitor.hpp"

#include <cstdio>

namespace draftlab::msi {

std::string to_string(MonitorEvent::Kind kind) { return kind == MonitorEvent::Kind::dropout ? "dropout" : "frozen"; }

StreamMonitor::StreamMonitor(MonitorOptions options, ReadingSink on_reading, EventSink on_event)
    : options_(options), on_reading_(std::move(on_reading)), on_event_(std::move(on_event)) {}

void StreamMonitor::settle(bool ended) {
  if (frozen_) {
    char detail[160];
    std::snprintf(detail, sizeof detail, "%.6g kN repeated exactly for %.3g s; %llu stale readings dropped", last_kN_,
                  last_at_s_ - frozen_since_s_, static_cast<unsigned long long>(frozen_count_));
    on_event_({MonitorEvent::Kind::frozen, frozen_since_s_, last_at_s_ - frozen_since_s_, frozen_count_, detail});
    frozen_ = false;
    frozen_count_ = 0;
  } else {
    for (auto& r : held_) on_reading_(std::move(r));
  }
  held_.clear();
  if (ended) have_last_ = false;
}

void StreamMonitor::push(TimedReading r) {
  const double t = r.received_at_s;
  if (have_last_ && options_.dropout_after_s > 0 && t - last_at_s_ > options_.dropout_after_s) {
    char detail[120];
    std::snprintf(detail, sizeof detail, "no reading for %.3g s", t - last_at_s_);
    on_event_({MonitorEvent::Kind::dropout, last_at_s_, t - last_at_s_, 0, detail});
  }
  const bool repeat = have_last_ && options_.frozen_after_s > 0 && r.reading.kN == last_kN_;
  last_at_s_ = t;
  if (repeat) {
    if (frozen_) {
      ++frozen_count_;
      return;
    }
    held_.push_back(std::move(r));
    if (t - repeat_since_s_ >= options_.frozen_after_s) {
      frozen_ = true;
      frozen_since_s_ = repeat_since_s_;
      frozen_count_ = held_.size();
      held_.clear();
    }
    return;
  }
  settle(false);
  have_last_ = true;
  last_kN_ = r.reading.kN;
  repeat_since_s_ = t;
  on_reading_(std::move(r));
}

void StreamMonitor::finish() { settle(true); }

void StreamMonitor::restart() { settle(true); }

}  // namespace draftlab::msi

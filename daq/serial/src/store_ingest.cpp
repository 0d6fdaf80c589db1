#include "draftlab/serial/store_ingest.hpp"

#include <cstdio>
#include <type_traits>
#include <variant>

#include "draftlab/core/time.hpp"

namespace draftlab::serial {

double epoch_seconds(SystemTime t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

StoreIngest::StoreIngest(store::Store& store, store::Id session, std::unique_ptr<msi::LineFormat> format)
    : store_(store), session_(session), parser_(std::move(format)) {
  // What the caller wrote before (the session) is made durable first: it is not among the
  // held writes, so a full disk now would lose it from under the runs that refer to it.
  store_.commit();
  store_.hold_writes_when_full(true);
}

store::Id StoreIngest::begin_run(const store::RunInfo& info) {
  run_ = store_.begin_run(session_, info);
  run_kN_.clear();
  run_rejected_ = 0;
  commit_quietly();
  return *run_;
}

void StoreIngest::end_run(SystemTime at) {
  if (!run_) return;
  store_.end_run(*run_, epoch_seconds(at));
  commit_quietly();
  run_.reset();
}

StoreIngest::StoreIngest(store::Store& store, IntoRun into, std::unique_ptr<msi::LineFormat> format)
    : store_(store), session_(0), parser_(std::move(format)), run_(into.run) {}

void StoreIngest::finish(SystemTime at) {
  if (auto o = parser_.finish()) store_outcome(std::move(*o), epoch_seconds(at));
}

LineOutcome StoreIngest::store_outcome(msi::Outcome&& outcome, double at_s) {
  if (auto* r = std::get_if<msi::Reading>(&outcome)) {
    if (run_) {
      store_.append_reading(*run_, at_s, r->kN, std::string(msi::to_string(r->mode)), r->raw);
      run_kN_.push_back(r->kN);
    }
    return {false, r->kN, std::string(msi::to_string(r->mode)), false};
  }
  auto& x = std::get<msi::Rejected>(outcome);
  if (run_) {
    store_.append_event(*run_, at_s, "rejected", std::string(msi::to_string(x.reason)), x.detail, x.raw);
    ++run_rejected_;
  }
  return {true, 0.0, "", x.reason != msi::RejectReason::first_line};
}

std::vector<LineOutcome> StoreIngest::feed(const std::uint8_t* data, std::size_t size, SystemTime received_at) {
  const double at_s = epoch_seconds(received_at);
  if (run_) store_.append_raw(*run_, at_s, std::string(reinterpret_cast<const char*>(data), size));
  std::vector<LineOutcome> out;
  parser_.feed(std::span<const std::uint8_t>(data, size),
               [&](msi::Outcome&& o) { out.push_back(store_outcome(std::move(o), at_s)); });
  return out;
}

void StoreIngest::reopened(SystemTime at) {
  if (auto o = parser_.restart()) store_outcome(std::move(*o), epoch_seconds(at));
}

void StoreIngest::record(const WatchdogEvent& event, SystemTime at, SystemTime since) {
  std::string detail = event.detail + "; since " + format_utc(epoch_seconds(since));
  if (!run_) {
    std::fprintf(stderr, "draftlab log: between runs: %s: %s\n", event_name(event.kind), detail.c_str());
    return;
  }
  // The count and the span let a summary find a frozen stretch's readings (runs --drop-frozen).
  store_.append_event(*run_, epoch_seconds(at), event_name(event.kind), "", detail, "", event.count,
                      epoch_seconds(at) - epoch_seconds(since));
}

void StoreIngest::commit_quietly() {
  try {
    if (store_.try_commit() || problem_) return;
    const auto o = store_.outage();
    const double held_s = epoch_seconds(std::chrono::system_clock::now()) - o->since_s;
    if (held_s > outage_limit_.count()) {
      char text[160];
      std::snprintf(text, sizeof text, "writes to the store have failed for %.1f s (--disk-outage-s %g): ", held_s,
                    outage_limit_.count());
      problem_ = text + o->why;
    }
  } catch (const store::StoreLost& e) {
    if (!problem_) problem_ = e.what();
  } catch (const std::exception& e) {
    if (!problem_) problem_ = std::string("cannot write the store: ") + e.what();
  }
}

void StoreIngest::commit() {
  commit_quietly();
  if (problem_) throw std::runtime_error(*problem_);
}

std::string StoreIngest::warning() const {
  const auto o = store_.outage();
  if (!o) return "";
  char text[120];
  std::snprintf(text, sizeof text, "%s %.0f s: %zu readings held, retrying",
                o->why == "disk full" ? "DISK FULL" : "STORE WRITE ERROR",
                epoch_seconds(std::chrono::system_clock::now()) - o->since_s, o->held_readings);
  return text;
}

std::optional<std::string> StoreIngest::settle() {
  commit_quietly();
  const auto o = store_.outage();
  if (!problem_ && !o) return std::nullopt;
  std::string what = problem_ ? *problem_ : "the store refuses writes: " + o->why;
  try {
    const std::string copy = store_.rescue();
    return what + ". Everything logged is rescued to " + copy + ", a complete copy of the store: use it in place of " +
           store_.path();
  } catch (const std::exception& e) {
    std::string lost = o ? std::to_string(o->held_readings) + " readings (and " +
                               std::to_string(o->held_writes - o->held_readings) + " other writes) could not be stored"
                         : "the store, now held only by this process's open file, is lost at exit";
    return what + ". " + lost + "; " + e.what();
  }
}

}  // namespace draftlab::serial

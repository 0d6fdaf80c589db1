#include "draftlab/serial/store_ingest.hpp"

#include <cstdio>
#include <type_traits>
#include <variant>

#include "draftlab/core/time.hpp"

namespace draftlab::serial {

double epoch_seconds(SystemTime t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

StoreIngest::StoreIngest(store::Store& store, store::Id session, std::unique_ptr<msi::LineFormat> format)
    : store_(store), session_(session), parser_(std::move(format)) {}

store::Id StoreIngest::begin_run(const store::RunInfo& info) {
  run_ = store_.begin_run(session_, info);
  run_kN_.clear();
  run_rejected_ = 0;
  store_.commit();
  return *run_;
}

void StoreIngest::end_run(SystemTime at) {
  if (!run_) return;
  store_.end_run(*run_, epoch_seconds(at));
  store_.commit();
  run_.reset();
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
  store_.append_event(*run_, epoch_seconds(at), event_name(event.kind), "", detail);
}

void StoreIngest::commit() { store_.commit(); }

}  // namespace draftlab::serial

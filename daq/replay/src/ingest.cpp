#include "draftlab/replay/ingest.hpp"

namespace draftlab::replay {

Ingest::Ingest(store::Store& store, store::Id run, std::unique_ptr<msi::LineFormat> format,
               msi::MonitorOptions monitor)
    : store_(store),
      run_(run),
      parser_(std::move(format)),
      monitor_(
          monitor,
          [this](msi::TimedReading&& r) {
            store_.append_reading(run_, r.received_at_s, r.reading.kN, std::string(msi::to_string(r.reading.mode)),
                                  r.reading.raw);
            ++stored_;
          },
          [this](msi::MonitorEvent&& e) {
            frozen_dropped_ += e.count;
            store_.append_event(run_, e.at_s, msi::to_string(e.kind), "", e.detail, "",
                                static_cast<std::int64_t>(e.count), e.duration_s);
          }) {}

void Ingest::outcome(double at_s, msi::Outcome&& o) {
  if (auto* r = std::get_if<msi::Reading>(&o)) {
    monitor_.push({std::move(*r), at_s});
    return;
  }
  auto& rej = std::get<msi::Rejected>(o);
  store_.append_event(run_, at_s, "rejected", std::string(msi::to_string(rej.reason)), rej.detail, rej.raw);
}

void Ingest::bytes(double at_s, std::string_view data) {
  store_.append_raw(run_, at_s, std::string(data));
  parser_.feed(data, [&](msi::Outcome&& o) { outcome(at_s, std::move(o)); });
}

void Ingest::restart(double at_s, const std::string& why) {
  store_.append_event(run_, at_s, "reconnect", "", why);
  if (auto o = parser_.restart()) outcome(at_s, std::move(*o));
  monitor_.restart();
}

void Ingest::finish(double at_s) {
  if (auto o = parser_.finish()) outcome(at_s, std::move(*o));
  monitor_.finish();
}

}  // namespace draftlab::replay

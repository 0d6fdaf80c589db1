#pragma once
// Bytes of one run's stream -> parser -> monitor -> store. The one path from bytes to stored
// readings, used by replay here and open to the live logger: whatever delivers the bytes
// (a capture, a port) calls bytes() with their arrival time; nothing here reads a clock.
#include <cstdint>
#include <memory>
#include <string_view>

#include "draftlab/msi/monitor.hpp"
#include "draftlab/msi/parser.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::replay {

class Ingest {
 public:
  Ingest(store::Store& store, store::Id run, std::unique_ptr<msi::LineFormat> format,
         msi::MonitorOptions monitor = {});
  Ingest(const Ingest&) = delete;
  Ingest& operator=(const Ingest&) = delete;

  // Bytes that arrived at `at_s` (epoch seconds): stored raw, then parsed; each line they
  // complete is stamped with this time.
  void bytes(double at_s, std::string_view data);
  // The stream restarted (reconnect): logs the event, drops the pending fragment and the next line.
  void restart(double at_s, const std::string& why);
  // End of stream: flushes a pending fragment and what the monitor holds. Does not end the run.
  void finish(double at_s);

  const msi::Counts& counts() const { return parser_.counts(); }
  std::uint64_t stored_readings() const { return stored_; }
  std::uint64_t frozen_dropped() const { return frozen_dropped_; }

 private:
  void outcome(double at_s, msi::Outcome&& o);
  store::Store& store_;
  store::Id run_;
  msi::Parser parser_;
  msi::StreamMonitor monitor_;
  std::uint64_t stored_ = 0;
  std::uint64_t frozen_dropped_ = 0;
};

}  // namespace draftlab::replay

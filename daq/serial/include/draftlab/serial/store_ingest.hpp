#pragma once
// The Ingest the command line uses: bytes through the MSI parser (daq/msi) into the store
// (daq/store), each reading, rejected line, watchdog event and the raw bytes of the run.
// Between runs of a run sheet the parser keeps its framing but nothing is stored.
#include <optional>
#include <string>
#include <vector>

#include "draftlab/msi/parser.hpp"
#include "draftlab/serial/logger.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::serial {

double epoch_seconds(SystemTime t);

class StoreIngest : public Ingest {
 public:
  StoreIngest(store::Store& store, store::Id session, std::unique_ptr<msi::LineFormat> format);

  // Opens a run and commits it, so even a run killed at once exists.
  store::Id begin_run(const store::RunInfo& info);
  void end_run(SystemTime at);
  // Stores into a run opened elsewhere (a replay's, inside its one transaction); no commit.
  void attach_run(store::Id run);
  // The end of a recorded stream: a pending fragment becomes a rejected line.
  void finish(SystemTime at);
  const msi::Counts& counts() const { return parser_.counts(); }
  bool in_run() const { return run_.has_value(); }
  std::optional<store::Id> run() const { return run_; }

  // The run so far, for the status line.
  long run_readings() const { return static_cast<long>(run_kN_.size()); }
  long run_rejected() const { return run_rejected_; }
  const std::vector<double>& run_kN() const { return run_kN_; }

  std::vector<LineOutcome> feed(const std::uint8_t* data, std::size_t size, SystemTime received_at) override;
  void reopened(SystemTime at) override;
  void record(const WatchdogEvent& event, SystemTime at, SystemTime since) override;
  void commit() override;

 private:
  LineOutcome store_outcome(msi::Outcome&& outcome, double at_s);

  store::Store& store_;
  store::Id session_;
  msi::Parser parser_;
  std::optional<store::Id> run_;
  std::vector<double> run_kN_;
  long run_rejected_ = 0;
};

}  // namespace draftlab::serial

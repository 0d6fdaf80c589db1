#pragma once
// The Ingest the command line uses: bytes through the MSI parser (daq/msi) into the store
// (daq/store), each reading, rejected line, watchdog event and the raw bytes of the run.
// Between runs of a run sheet the parser keeps its framing but nothing is stored.
//
// Nothing logged is lost to the store's troubles: a full disk holds the writes in memory and
// retries them at every commit; only an outage longer than the limit ends logging. A store
// whose file is deleted or moved ends it too. Either way settle() rescues what was logged.
#include <chrono>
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
  // A live session's ingest: commits what the caller wrote first, and holds writes when the disk is full.
  StoreIngest(store::Store& store, store::Id session, std::unique_ptr<msi::LineFormat> format);
  // Stores into a run opened elsewhere (a replay's, inside its one transaction): commits nothing
  // and holds nothing, so the caller's transaction stays all or nothing.
  struct IntoRun {
    store::Id run;
  };
  StoreIngest(store::Store& store, IntoRun into, std::unique_ptr<msi::LineFormat> format);

  // How long the disk may stay full before logging ends (default 300 s).
  void set_disk_outage_limit(std::chrono::duration<double> limit) { outage_limit_ = limit; }

  // Opens a run and commits it, so even a run killed at once exists.
  store::Id begin_run(const store::RunInfo& info);
  void end_run(SystemTime at);
  // The end of a recorded stream: a pending fragment becomes a rejected line.
  void finish(SystemTime at);
  const msi::Counts& counts() const { return parser_.counts(); }
  bool in_run() const { return run_.has_value(); }
  std::optional<store::Id> run() const { return run_; }

  // The run so far, for the status line.
  long run_readings() const { return static_cast<long>(run_kN_.size()); }
  long run_rejected() const { return run_rejected_; }
  const std::vector<double>& run_kN() const { return run_kN_; }

  // For the status line: the disk outage now going on, or empty.
  std::string warning() const;
  // Why logging must end (the store lost, a long outage), once it must.
  const std::optional<std::string>& problem() const { return problem_; }
  // Called once logging has ended: empty when everything logged is in the store; otherwise
  // what went wrong and the rescue copy that holds it all (or what could not be kept).
  std::optional<std::string> settle();

  std::vector<LineOutcome> feed(const std::uint8_t* data, std::size_t size, SystemTime received_at) override;
  void reopened(SystemTime at) override;
  void record(const WatchdogEvent& event, SystemTime at, SystemTime since) override;
  void commit() override;

 private:
  LineOutcome store_outcome(msi::Outcome&& outcome, double at_s);
  // A commit that records, rather than throws, why logging must end.
  void commit_quietly();

  store::Store& store_;
  store::Id session_;
  msi::Parser parser_;
  std::optional<store::Id> run_;
  std::vector<double> run_kN_;
  long run_rejected_ = 0;
  std::chrono::duration<double> outage_limit_{300.0};
  std::optional<std::string> problem_;
};

}  // namespace draftlab::serial

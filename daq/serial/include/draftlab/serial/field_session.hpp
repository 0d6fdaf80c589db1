#pragma once
// A field session as one object: the run sheet (daq/plan) walked by operator commands, the
// stream into the store (StoreIngest), the live net draft against a prediction (daq/runs), and
// what the operator sees, as text: messages, run summaries and a two-line status. The Logger
// feeds it as its Ingest; the command line wires options, terminal and port to it, so all of
// it is tested without a port, a terminal or Qt.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "draftlab/core/treatment.hpp"
#include "draftlab/msi/format.hpp"
#include "draftlab/plan/sheet.hpp"
#include "draftlab/plan/walker.hpp"
#include "draftlab/runs/summary.hpp"
#include "draftlab/serial/store_ingest.hpp"
#include "draftlab/store/store.hpp"

namespace draftlab::serial {

// A predicted specific draft (kN/cm) for a treatment, or nullopt when the source has none.
using Predictor = std::function<std::optional<double>(const Treatment&)>;

struct SessionRun {
  store::RunInfo info;                 // stored at the run's start (start time, format, source set then)
  std::optional<Treatment> treatment;  // for the prediction; none for a rolling run
};
SessionRun session_run(const plan::PlannedRun& planned);
std::string label(const SessionRun& run);

struct FieldSessionConfig {
  std::vector<SessionRun> runs;  // the run sheet, or the one run
  bool walking = false;          // a sheet walked by operator commands; else the run starts at once
  std::string session_source;    // stored with the session (port and line settings)
  std::string session_note;
  std::string format_name;  // the line format, stored with each run
  std::string run_source;   // the port path, stored with each run
  Predictor predict;
  std::optional<double> rolling_kN;  // given; else the rolling run nearest in time, as `runs` finds it
  std::optional<double> duration_s;  // the logger stops this long after the session starts
  std::optional<double> disk_outage_s;  // a full disk holds readings this long (StoreIngest's default otherwise)
};

struct FieldOutput {
  std::function<void(const std::string&)> say;   // a line for the operator (the screen)
  std::function<void(const std::string&)> warn;  // a message (the error stream)
};

// A 24-column terminal is rare in a tractor cab, an 80-column one is the floor.
inline constexpr std::size_t kStatusColumns = 80;
struct StatusLines {
  std::string first;   // what is logged: run, treatment, elapsed time, the --duration countdown
  std::string second;  // the figures of the run being logged, or the live reading between runs
};

class FieldSession : public Ingest {
 public:
  // Opens the session in the store.
  FieldSession(store::Store& store, FieldSessionConfig config, std::unique_ptr<msi::LineFormat> format,
               FieldOutput output, SystemTime now);

  // The single run starts at once; a sheet says what is already stored (a resume) and prompts.
  void start(SystemTime now);
  void command(std::string_view line, SystemTime now);
  void end_of_input(SystemTime now);
  // The logger stopped (why: "duration reached", "SIGINT", ...): ends the run being logged.
  void close(const std::string& why, SystemTime now);
  // Called when the walk is over, to stop the logger.
  std::function<void()> on_finish;

  StatusLines status(SystemTime now) const;
  // After the logger stopped: why logging had to end (the store lost, a long disk outage), with
  // what was rescued, or nullopt when everything was stored (StoreIngest::settle).
  std::optional<std::string> settle() { return ingest_.settle(); }

  store::Id session() const { return session_; }
  int runs_logged() const { return runs_logged_; }
  bool finished() const { return walker_.finished(); }
  bool in_run() const { return ingest_.in_run(); }
  std::optional<store::Id> run() const { return ingest_.run(); }
  const plan::PlanWalker& walker() const { return walker_; }

  std::vector<LineOutcome> feed(const std::uint8_t* data, std::size_t size, SystemTime received_at) override;
  void reopened(SystemTime at) override;
  void record(const WatchdogEvent& event, SystemTime at, SystemTime since) override;
  void commit() override;

 private:
  struct Live {
    std::optional<double> median_kN;
    runs::NetDraft net;
    std::optional<double> predicted_kN_per_cm;
  };
  Live live() const;
  void begin(std::size_t index, SystemTime now);
  void end(const std::string& outcome, const std::string& why, SystemTime now);
  void apply(const std::vector<plan::PlanStep>& steps, SystemTime now);
  void prompt();
  // The stored run of each planned run already logged (a resumed sheet), else nullopt.
  std::vector<std::optional<store::Id>> already_logged() const;
  static std::vector<bool> logged_flags(const std::vector<std::optional<store::Id>>& runs);

  store::Store& store_;
  FieldSessionConfig config_;
  FieldOutput out_;
  store::Id session_;
  StoreIngest ingest_;
  plan::PlanWalker walker_;
  SystemTime session_started_;
  // The run being logged.
  std::optional<std::size_t> current_;
  SystemTime run_started_{};
  std::optional<double> predicted_kN_per_cm_;
  runs::Rolling rolling_;
  bool all_gross_ = true;
  long dropouts_ = 0, frozen_ = 0, bursts_ = 0, vanishings_ = 0;
  // The stream.
  std::optional<double> last_value_;
  bool connected_ = true;
  // The latest stored run of each planned run, for exclusions and notes.
  std::map<std::size_t, store::Id> run_of_;
  std::optional<store::Id> last_run_;
  int runs_logged_ = 0;
};

}  // namespace draftlab::serial

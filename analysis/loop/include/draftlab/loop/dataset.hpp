#pragma once
// The closed loop reads a measured dataset (DESIGN.md, "File formats"): the treatment
// columns, measured_kN_per_cm, and whatever else the file carries. Every column other than
// the design and the response is a candidate explanation of the residual.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/treatment.hpp"

namespace draftlab::loop {

struct Run {
  // The nominal treatment. Its attained_depth_cm is left empty so that a model given this
  // treatment predicts what it was asked for; the measured attained depth is kept below.
  Treatment treatment;
  double measured_kN_per_cm = 0.0;
  std::optional<double> predicted_kN_per_cm;  // a column of the file (e.g. the thesis's EDEM column)
  std::optional<double> attained_depth_cm;
  std::optional<double> run_order;     // 1, 2, ... in the order the runs were made
  std::optional<double> started_at_s;  // seconds since the epoch, from started_at_utc
  // The instrument's session (zeroed at its start): a `session` column, else the UTC date of
  // started_at_utc.
  std::optional<std::string> session;
  std::map<std::string, double> columns;  // every other numeric column, by name
  long line = 0;                           // in the file, for messages
};

struct Dataset {
  std::string file;
  std::vector<Run> runs;
  // Numeric columns beyond the design and the response, in file order, that every run has.
  // Includes run_order, attained_depth_cm and started_at_utc (as hours since the first run)
  // when present, so the residual regressions see them.
  std::vector<std::string> covariates;

  bool has_attained_depth() const;  // every run has one
  bool has_run_order() const;
  bool has_start_times() const;
  bool has_predictions() const;  // every run has predicted_kN_per_cm
  bool has_sessions() const;     // every run has a session
  std::string session_source;    // "session column" or "date of started_at_utc"
  std::vector<int> blocks() const;  // distinct, sorted; {0} for a design without blocks
  // The value of a covariate for run i (throws std::out_of_range for an unknown name).
  double covariate(std::size_t run, const std::string& name) const;
};

// Reads and validates a measured dataset. InputError (file, line, column) for a missing
// column, a cell that is not a number, or a treatment no tine can run.
Dataset read_measured(const std::string& path);
Dataset parse_measured(const std::string& text, const std::string& file_name);

// Joins a side table of attained depths (thesis Table 5.16, data/thesis/thesis_attained_depth.csv:
// rake_deg, nominal_depth_cm (or depth_cm), attained_depth_cm, optionally block and speed_kph)
// onto the runs by their levels. A run without a matching row is an InputError naming the
// run's line; a row that matches no run is ignored.
void join_attained_depths(Dataset& data, const csv::Table& side);

// Predictions from a file with the treatment columns and predicted_kN_per_cm, joined onto
// the runs by the one join rule (stats/prediction_table.hpp: the run's block wins, a row
// without a block holds for every block). A run without a prediction is an InputError naming
// the measured file's line.
void join_predictions(Dataset& data, const csv::Table& predicted);

}  // namespace draftlab::loop

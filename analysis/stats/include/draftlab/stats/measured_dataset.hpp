#pragma once
// The measured dataset (docs/reference/formats.md, "The measured dataset"): the one type and the
// one reader of it for every command that reads one (stats, compare, loop, study). The treatment
// columns, measured_kN_per_cm, and whatever else the file carries; the loop takes every numeric
// column beyond the design and the response as a candidate explanation of the residual.
// Predictions join onto it by the one rule in prediction_table.hpp.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/treatment.hpp"
#include "draftlab/stats/prediction_table.hpp"

namespace draftlab::stats {

struct MeasuredRun {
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
  // Every column other than the design and the response whose cells are all numbers, by name
  // (width_cm, replicate, run_order, attained_depth_cm included when they are).
  std::map<std::string, double> columns;
  long line = 0;  // in the file, for messages
};

struct MeasuredDataset {
  std::string file;
  std::vector<MeasuredRun> runs;
  // The names of MeasuredRun::columns, in file order.
  std::vector<std::string> numeric_columns;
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
// column, a cell that is not a number, an unreadable started_at_utc, an attained depth beyond
// twice the nominal, a file without runs, or a treatment no tine can run.
MeasuredDataset measured_dataset(const csv::Table& table);
MeasuredDataset read_measured(const std::string& path);
MeasuredDataset parse_measured(const std::string& text, const std::string& file_name);

// Joins a side table of attained depths (thesis Table 5.16, data/thesis/thesis_attained_depth.csv:
// rake_deg, nominal_depth_cm (or depth_cm), attained_depth_cm, optionally block and speed_kph)
// onto the runs by their levels. A run without a matching row is an InputError naming the
// run's line; a row that matches no run is ignored.
void join_attained_depths(MeasuredDataset& data, const csv::Table& side);

// Predictions joined onto the runs by the one join rule (prediction_table.hpp: the run's block
// wins, a row without a block holds for every block). A run without a prediction is an
// InputError naming the measured file's line.
void join_predictions(MeasuredDataset& data, const PredictionTable& predicted);
void join_predictions(MeasuredDataset& data, const csv::Table& predicted);

}  // namespace draftlab::stats

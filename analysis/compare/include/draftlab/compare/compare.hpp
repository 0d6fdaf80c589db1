#pragma once
// Measured against predicted, treatment by treatment. Measured runs (one per block and
// treatment) are joined with predictions (usually one per treatment, without a block). A
// predictions file whose treatments do not match the measured ones is an error that lists
// every treatment at fault with its file and line; nothing is joined silently.
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/treatment.hpp"
#include "draftlab/stats/measured_dataset.hpp"
#include "draftlab/stats/prediction_table.hpp"

namespace draftlab::compare {

// The measured dataset, the prediction table and their join rule are stats'
// (measured_dataset.hpp, prediction_table.hpp), shared with the loop, log and study.
using Prediction = stats::Prediction;
using Predictions = stats::PredictionTable;

// For the live logger: the predicted specific draft for the treatment being run, if any.
std::optional<double> predicted_for(const Predictions& predictions, const Treatment& treatment);
// "predicted 0.410 kN/cm" or "no prediction for this treatment".
std::string prediction_text(const Predictions& predictions, const Treatment& treatment);

// Differences are measured minus predicted (the residual, the thesis's "Exp - EDEM"); the
// percent is relative to the prediction, so +10 % reads "measured 10 % above predicted".
double difference_kN_per_cm(double measured_kN_per_cm, double predicted_kN_per_cm);
std::optional<double> difference_percent(double measured_kN_per_cm, double predicted_kN_per_cm);
// End of a run in the logger: "measured 0.412 kN/cm, predicted 0.410 kN/cm, difference
// +0.002 kN/cm (+0.5 %)", or "measured 0.412 kN/cm, no prediction for this treatment".
std::string run_difference_text(double measured_kN_per_cm, std::optional<double> predicted_kN_per_cm);

struct Pair {
  stats::MeasuredRun run;
  Prediction prediction;
  double difference_kN_per_cm() const { return run.measured_kN_per_cm - prediction.predicted_kN_per_cm; }
};

struct Comparison {
  std::string measured_file, predicted_file;
  std::vector<Pair> pairs;  // in the measured file's order
  std::string model;        // Predictions::model(), named on every figure
};

// One treatment that does not join, with where to look.
struct Mismatch {
  InputLocation where;      // the first line concerned
  std::vector<long> lines;  // every line of that treatment in that file
  std::string message;
};

class MismatchError : public InputError {
 public:
  explicit MismatchError(std::vector<Mismatch> mismatches);
  const std::vector<Mismatch>& mismatches() const { return mismatches_; }

 private:
  std::vector<Mismatch> mismatches_;
};

// Throws MismatchError listing, one per treatment, each measured treatment with no prediction
// and each predicted treatment no measured run uses.
Comparison join(const stats::MeasuredDataset& measured, const Predictions& predictions);

// The cell of a treatment over its blocks.
struct TreatmentSummary {
  Treatment treatment;  // block 0
  std::size_t runs = 0;
  double measured_mean_kN_per_cm = 0.0;
  std::optional<double> measured_sd_kN_per_cm;  // sample SD (n - 1); none for a single run
  double predicted_kN_per_cm = 0.0;             // mean over the runs' predictions
  double difference_kN_per_cm = 0.0;            // measured mean - predicted
  std::optional<double> difference_percent;
};

// Sorted by speed, rake, depth, width.
std::vector<TreatmentSummary> per_treatment(const Comparison& comparison);

}  // namespace draftlab::compare

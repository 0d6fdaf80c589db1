#pragma once
// The thesis study end to end (`draftlab study`): every model's predictions of the measured runs
// scored against them, the side-by-side reports and the closed loop, written into one folder.
// Which models run, and what they cost, is the command line's (its model catalogue); this library
// does the rest, so the command is options and calls.
#include <filesystem>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/loop/baseline.hpp"
#include "draftlab/models/predict_table.hpp"
#include "draftlab/stats/measured_dataset.hpp"
#include "draftlab/stats/replicate_noise.hpp"

namespace draftlab::study {

struct ScoredModel {
  std::string name;
  models::ErrorSummary errors;
  stats::ReplicateReport replicates;  // the runs' floor, and the model's lack of fit above it
};

// The treatments a model is asked for: each run's, at the depth the tine reached when the file
// says (a model predicts the attained depth).
std::vector<Treatment> treatments_of(const stats::MeasuredDataset& measured);

// Predictions (kN/cm, one per run) scored: errors, and the replicate floor (the blocks of one
// treatment are its replicates).
ScoredModel score(const std::string& name, const stats::MeasuredDataset& measured,
                  const std::vector<double>& predicted_kN_per_cm);
// A model's rows for treatments_of(measured) written to out_dir/predicted_NAME.csv, and scored.
ScoredModel write_and_score(const std::string& name, const DraftModel& model,
                            const std::vector<models::PredictedRow>& rows, const stats::MeasuredDataset& measured,
                            const std::filesystem::path& out_dir);

// model_errors.csv: one line per model; the replicate columns stay empty where the data have no
// replicated treatment (no floor) or the model's prediction varies within a treatment (no split).
std::string errors_table(const std::vector<ScoredModel>& scored);

// The side-by-side report of measured against one predictions file, in dir; its index page.
std::filesystem::path write_report(const stats::MeasuredDataset& measured, const std::filesystem::path& predictions,
                                   const std::filesystem::path& dir);

// The closed loop on one baseline: out_dir/loop_NAME.json and loop_NAME/index.html. Returns the
// line the command prints ("Closed loop, NAME: cv_rmse A -> B kN/cm; + effect ...").
std::string write_loop(const stats::MeasuredDataset& data, const loop::Baseline& baseline,
                       const std::filesystem::path& out_dir, const std::string& name);

}  // namespace draftlab::study

#pragma once
// The closed loop: residuals of a model against measured draft, calibration of the model's
// declared soil strength, then effects from the library added one at a time while they pay
// in cross-validated error, with errors before, calibrated and after.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/loop/baseline.hpp"
#include "draftlab/stats/measured_dataset.hpp"
#include "draftlab/loop/effect.hpp"
#include "draftlab/loop/structure.hpp"

namespace draftlab::loop {

struct LoopOptions {
  bool calibrate = true;
  // An effect pays when all hold: the nested F test on the robust residual SS (squares
  // within 2.5 robust sigma, linear beyond, the Huber form) gives
  // p < max_p, AICc falls by more than min_aicc_drop, and the robust cross-validated error
  // falls by more than min_cv_gain (a fraction).
  double max_p = 0.01;
  double min_aicc_drop = 2.0;
  double min_cv_gain = 0.03;
  // ... and one of its parameters lies this many standard errors from its null value (a
  // gain that comes from the shared calibration moving, not from the effect, fails this).
  double min_wald_z = 2.5;
  // Two paying effects are confounded when their fitted changes to the prediction correlate
  // above this over the runs and the data prefer neither clearly (the cross-validated gain of
  // the second is within confounded_gain_share of the first's).
  double confounding_r = 0.9;
  double confounded_gain_share = 0.75;
  std::size_t k_folds = 8;  // when the data have fewer than three blocks
  std::vector<std::string> effects;  // empty: the whole library
  // Cross-validation by refitting without each fold (exact) or by one Gauss-Newton step from
  // the full fit (default; see loop.cpp).
  bool exact_cv = false;
};

struct Metrics {
  double rmse = 0.0, mae = 0.0, bias = 0.0, r2 = 0.0;  // in sample; bias = mean(measured - predicted)
  double cv_rmse = 0.0, cv_mae = 0.0, cv_bias = 0.0, cv_r2 = 0.0;
  double cv_robust_rmse = 0.0;  // cross-validated, Huber form beyond 2.5 robust sigma
};

struct FittedParameter {
  std::string name, unit;
  double value = 0.0;
  double standard_error = 0.0;  // NaN where the data do not identify it
  // The Wald test's: with the stage's parameters that have no null (a layer's depth) held at
  // their fit (fit.hpp, standard_errors_holding).
  double wald_standard_error = 0.0;
  bool at_bound = false;
};

// One model: the baseline, its calibration and the effects, fitted, with its predictions.
struct Stage {
  std::string label;  // "before", "calibrated", "+ soil_layer", ...
  std::vector<FittedParameter> calibration;
  std::vector<std::pair<std::string, std::vector<FittedParameter>>> effects;
  std::vector<double> predicted;     // in sample, per run
  std::vector<double> cv_predicted;  // each run predicted by the fit without its fold
  Metrics metrics;
  std::size_t n_parameters = 0;
  double scale = 0.0;  // robust sigma of the in-sample residuals
};

struct AddedEffect {
  std::string name;
  std::string meaning, signature, extension;
  std::vector<FittedParameter> parameters;  // as fitted in the final model
  std::vector<std::pair<std::string, std::string>> notes;
  double cv_rmse_before = 0.0, cv_rmse_after = 0.0;
  double cv_robust_before = 0.0, cv_robust_after = 0.0;
  double p = 1.0;
  double aicc_before = 0.0, aicc_after = 0.0;
  Metrics after;  // the model once this effect was added
};

struct Rejected {
  std::string name;
  std::string reason;
};

// The mean residual of one treatment cell (over its blocks and replicates).
struct ResidualCell {
  double speed_kph = 0.0, rake_deg = 0.0, depth_cm = 0.0;
  std::size_t runs = 0;
  double mean_kN_per_cm = 0.0;
  double sd_kN_per_cm = std::numeric_limits<double>::quiet_NaN();  // sample SD; NaN for one run
};

// Residual structure the vocabulary does not explain: the candidate that would explain it
// needs parameters no soil or instrument can have (ParameterSpec), and nothing plausible comes
// close. The loop stops there and names no effect for it.
struct UnexplainedStructure {
  std::string reason;         // the sentence the report prints
  std::string closest_effect;
  std::string needs;          // "soil_layer.strength_ratio = 0.6 outside [1, 5]"
  std::vector<FittedParameter> parameters;  // as it would need them
  double cv_robust_current = 0.0, cv_robust_closest = 0.0, cv_robust_best_plausible = 0.0;
  std::vector<ResidualCell> residuals;  // of the model as it stands, per treatment
};

struct LoopResult {
  std::string model;
  std::size_t n_runs = 0;
  std::string cross_validation;  // "leave one block out (4 folds)" or "8-fold"
  std::string calibration_meaning;
  Stage before;
  std::optional<Stage> calibrated;
  Stage after;
  std::vector<Stage> steps;  // the model after each effect added, in order
  std::vector<AddedEffect> effects;
  std::vector<Rejected> rejected;
  std::vector<std::vector<std::string>> confounded;
  std::vector<std::size_t> outliers;  // runs beyond 3.5 robust sigma under the final model
  std::optional<UnexplainedStructure> unexplained;
  // Residual ANOVA and covariate regressions of the before, calibrated and after residuals.
  std::vector<std::pair<std::string, ResidualStructure>> structure;
};

// The fold of each run: its block when there are three or more blocks, else run index mod k.
std::vector<std::size_t> folds_for(const stats::MeasuredDataset& data, std::size_t k_folds, std::string* description = nullptr);

Metrics metrics_of(const stats::MeasuredDataset& data, const std::vector<double>& predicted, const std::vector<double>& cv_predicted);

LoopResult run_loop(const stats::MeasuredDataset& data, const Baseline& baseline, const LoopOptions& options = {});

// The JSON: {"model", "n_runs", "before", "calibrated", "after", "effects", "rejected"}
// and, beyond it, the cross-validation scheme, the confounded groups, the outliers, the
// residual structure at each stage and every run's predictions and residuals.
std::string to_json(const LoopResult& result, const stats::MeasuredDataset& data);

// Each run's plan under the final model's effects as fitted (effect.hpp), for re-running a
// model that can carry the effects itself (the DEM).
std::vector<Plan> final_plans(const LoopResult& result, const stats::MeasuredDataset& data, const Baseline& baseline);

// residual = measured - predicted, per run.
std::vector<double> residuals(const stats::MeasuredDataset& data, const std::vector<double>& predicted);
// The residuals' mean per treatment cell (speed, rake, depth), sorted by them.
std::vector<ResidualCell> residual_table(const stats::MeasuredDataset& data, const std::vector<double>& residuals_kN_per_cm);

}  // namespace draftlab::loop

#pragma once
// Bounded nonlinear least squares for the loop's few parameters: Levenberg-Marquardt with
// Marquardt's diagonal scaling (so parameters in kPa and in kN/cm per run fit alike), a
// forward-difference Jacobian, steps projected into the bounds, and the Huber loss (Huber
// 1964; tuning constant 1.345 sigma, sigma = 1.4826 MAD of the residuals) so that an outlying
// run pulls a fit no more than linearly. Each step is a reweighted Gauss-Newton step on the
// Huber loss, accepted when the loss falls; sigma is re-estimated between passes until it
// settles.
#include <functional>
#include <span>
#include <vector>

namespace draftlab::loop {

// Predictions for the given rows (indices into the response) at parameters theta.
using PredictFn = std::function<void(std::span<const double> theta, std::span<const std::size_t> rows,
                                     std::vector<double>& predicted)>;

struct FitProblem {
  PredictFn predict;
  const std::vector<double>* response = nullptr;  // one per run
  std::vector<std::size_t> rows;                   // the runs fitted
  std::vector<double> lower, upper;
  std::vector<std::vector<double>> starts;  // at least one; the best end point is kept
  bool robust = true;
  // The residual scale to start the Huber loss from (0: from the residuals at the start); a
  // fold's fit starts from the full fit's scale and so needs fewer passes.
  double initial_scale = 0.0;
};

struct FitResult {
  std::vector<double> theta;
  std::vector<double> standard_error;  // from sigma^2 (J'WJ)^-1 at the optimum; NaN if not identifiable
  std::vector<bool> at_bound;
  std::vector<double> residuals;  // for problem.rows, response - predicted
  std::vector<double> weights;    // the final Huber weights, for problem.rows
  double scale = 0.0;             // robust residual scale, 1.4826 MAD
  int iterations = 0;
  // d predicted / d theta at the optimum, column-major (rows: problem.rows), for one-step
  // cross-validation; empty when not computed.
  std::vector<double> jacobian;
};

FitResult fit(const FitProblem& problem);

// Standard errors with the parameters marked `held` fixed at the optimum (theirs NaN): sigma^2
// times the inverse of the free parameters' block of J'WJ. A parameter that exists only under the
// alternative (a layer's depth) is held so the others are tested at its fitted value, as Davies's
// test of such a hypothesis does (Biometrika 74, 1987); NaN throughout where not computed.
std::vector<double> standard_errors_holding(const FitResult& result, const std::vector<bool>& held);

// 1.4826 x the median absolute deviation about the median: sigma for normal residuals.
double robust_scale(std::span<const double> residuals);

}  // namespace draftlab::loop

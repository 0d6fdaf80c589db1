#pragma once
// The steady-state window of a force time series (a tine entering a bed, ploughing, leaving it):
// where the start-up and end transients stop, found automatically, with the window's mean and a
// confidence interval that allows for the autocorrelation of DEM force signals.
//
// Start and end are found with MSER (White 1997, "An effective truncation heuristic for bias
// reduction in simulation output", Simulation 69(6)): the truncation point d that minimises the
// squared standard error of the mean of what is kept, sum((x_i - mean)^2) / (n - d)^2, computed on
// batch means of `batch` samples (MSER-5 for batch = 5). The end transient is found the same way
// on the reversed series. The interval is by non-overlapping batch means with Student's t.
#include <cstddef>
#include <optional>
#include <span>
#include <string>

namespace draftlab::scenario {

struct SteadyStateOptions {
  std::size_t batch = 5;            // samples per MSER batch
  double min_window_fraction = 0.2; // a window shorter than this part of the series is refused
  std::size_t ci_batches = 10;      // batches for the confidence interval
  double confidence = 0.95;
  // The window is refused as drifting when its first and last thirds differ by more than this
  // many of their combined standard errors (the drift test of a steady plateau).
  double drift_sigmas = 4.0;
  // ... and by more than this fraction of the window's mean (DEM noise can make the standard
  // errors so small that a 1 % wobble would count as drift).
  double drift_fraction = 0.05;
};

struct SteadyWindow {
  std::size_t begin = 0;  // first sample of the window
  std::size_t end = 0;    // one past the last
  double t_begin_s = 0;
  double t_end_s = 0;
  double mean = 0;
  double ci_low = 0;
  double ci_high = 0;
  double std_error = 0;
};

struct SteadyStateResult {
  std::optional<SteadyWindow> window;
  std::string reason;  // why there is no window, when there is none
};

// times_s and values must have the same length (throws std::invalid_argument otherwise).
SteadyStateResult find_steady_window(std::span<const double> times_s, std::span<const double> values,
                                     const SteadyStateOptions& options = {});

// Integrated autocorrelation time (in samples, >= 0.5) of a series about its least-squares line,
// with Sokal's automatic window (the smallest lag M >= 5 tau(M)); A. D. Sokal, "Monte Carlo
// methods in statistical mechanics", 1997. White noise gives 0.5, AR(1) (1 + phi) / (2 (1 - phi)).
double integrated_autocorrelation_time(std::span<const double> values);

// MSER truncation index (in samples) of the start of a series.
std::size_t mser_truncation(std::span<const double> values, std::size_t batch);

// Mean and Student-t interval of a series by non-overlapping batch means.
struct MeanInterval {
  double mean = 0;
  double low = 0;
  double high = 0;
  double std_error = 0;
};
MeanInterval batch_means_interval(std::span<const double> values, std::size_t batches, double confidence);

}  // namespace draftlab::scenario

#pragma once
// Derivative-free minimisation for calibration, where each evaluation is a DEM simulation and
// the response is noisy: Nelder-Mead (Nelder & Mead 1965; the adaptive coefficients of Gao &
// Han 2012 for n dimensions) in the unit box, points outside it clamped to the boundary.
#include <functional>
#include <vector>

namespace draftlab::scenario {

struct NelderMeadOptions {
  double initial_step = 0.25;   // simplex edge in unit-box coordinates
  int max_evaluations = 40;
  double f_tolerance = 1e-8;    // stop when the simplex's values span less than this
  double x_tolerance = 1e-6;    // ... or its points lie closer than this
  double target_value = -1e300; // stop as soon as a value at or below this is found
  // Asked after every evaluation (with its point and value); true stops the search there.
  std::function<bool(const std::vector<double>&, double)> accept;
};

struct Evaluation {
  std::vector<double> x;
  double f;
};

struct NelderMeadResult {
  std::vector<double> x;
  double f = 0;
  int evaluations = 0;
  std::vector<Evaluation> history;  // every evaluation in order
  bool reached_target = false;
};

// Minimises f over [0,1]^n from x0 (clamped into the box).
NelderMeadResult nelder_mead(const std::function<double(const std::vector<double>&)>& f, std::vector<double> x0,
                             const NelderMeadOptions& options = {});

}  // namespace draftlab::scenario

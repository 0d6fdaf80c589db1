#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace draftlab::loop {

// One fitted parameter: its name (as the JSON writes it), unit, bounds, and the value the
// fit starts from (the null value: no effect, or the model as given). Extra starts are
// tried too where the fit has several minima (a layer's depth).
//
// lower/upper are what a soil or an instrument can have (a layer stronger below, adhesion
// >= 0, an attained depth no deeper than nominal): the fit stays inside them. An effect may
// also declare a wider range, fitted only to tell when the data want values no soil has; then
// the loop reports the residual structure as not explained by its vocabulary instead of naming
// the effect.
struct ParameterSpec {
  std::string name;
  std::string unit;
  double lower = 0.0;
  double upper = 0.0;
  double initial = 0.0;
  std::vector<double> other_starts;
  // Where the effect vanishes (0 for most, 1 for a ratio); NaN for a parameter that has no
  // such value (a layer's depth). An effect pays only if one of its parameters is away from
  // its null by more than the loop's Wald threshold in standard errors.
  double null_value = 0.0;
  // The wider range (NaN: none beyond lower/upper) and starts tried only in it.
  double wide_lower = std::numeric_limits<double>::quiet_NaN();
  double wide_upper = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> wide_starts;

  bool has_wide_range() const { return std::isfinite(wide_lower) || std::isfinite(wide_upper); }
  double fit_lower(bool wide) const { return wide && std::isfinite(wide_lower) ? wide_lower : lower; }
  double fit_upper(bool wide) const { return wide && std::isfinite(wide_upper) ? wide_upper : upper; }
  // Inside what a soil or an instrument can have (a relative tolerance for values on a bound).
  bool plausible(double v) const {
    const double tol = 1e-6 * std::max(1.0, std::abs(upper - lower));
    return v >= lower - tol && v <= upper + tol;
  }
};

}  // namespace draftlab::loop

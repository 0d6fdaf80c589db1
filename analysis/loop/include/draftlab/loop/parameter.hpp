#pragma once
#include <limits>
#include <string>
#include <vector>

namespace draftlab::loop {

// One fitted parameter: its name (as the JSON writes it), unit, bounds, and the value the
// fit starts from (the null value: no effect, or the model as given). Extra starts are
// tried too where the fit has several minima (a layer's depth).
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
};

}  // namespace draftlab::loop

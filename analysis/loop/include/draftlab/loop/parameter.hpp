#pragma once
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
};

}  // namespace draftlab::loop

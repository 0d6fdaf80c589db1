#pragma once
// The candidate effects: physical causes a model may lack. Each says what it means, what
// residual pattern it predicts, and how it extends a model; the loop fits its parameters
// and keeps it only where it pays in cross-validated error.
//
// An effect does not wrap the model in code of its own: it edits the plan by which one run is
// evaluated (the working depth, the soil strength above and below a layer, the adhesion on the
// tool, forces added to the output), and evaluate() turns the plan into a draft through the
// baseline. Effects therefore compose in a fixed physical order whatever order they were
// found in.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "draftlab/loop/baseline.hpp"
#include "draftlab/stats/measured_dataset.hpp"
#include "draftlab/loop/parameter.hpp"

namespace draftlab::loop {

struct Plan {
  double working_depth_cm = 0.0;
  double strength_ratio = 1.0;  // whole profile (spatial strength)
  // Below layer_depth_cm the strength is further multiplied by layer_strength_ratio.
  std::optional<double> layer_depth_cm;
  double layer_strength_ratio = 1.0;
  double adhesion_kPa = 0.0;
  double added_kN_per_cm = 0.0;  // forces the baseline does not carry (inertia, instrument)
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  virtual std::string meaning() const = 0;    // the physical cause
  virtual std::string signature() const = 0;  // the residual pattern it predicts
  virtual std::string extension() const = 0;  // how it extends an analytical model, the DEM, a table
  // Why it cannot be tried on these data (a column it needs is missing), or nothing.
  virtual std::optional<std::string> not_applicable() const = 0;
  virtual const std::vector<ParameterSpec>& parameters() const = 0;
  // Position in the physical order of evaluation: depth (0), strength (1, 2), tool (3),
  // forces added to the output (4, 5). Lower stages apply first.
  virtual int stage() const = 0;
  // Extra facts for the report, e.g. which column gives the position or the time.
  virtual std::vector<std::pair<std::string, std::string>> notes() const { return {}; }
  virtual void apply(std::size_t run, std::span<const double> values, Plan& plan) const = 0;
};

// The library, each effect bound to the dataset it will be fitted to (time origins, position
// references and bounds come from the data), in the order of effect_names().
std::vector<std::unique_ptr<Effect>> effect_library(const stats::MeasuredDataset& data, const Baseline& baseline);
// The library's effects by name, in its order (each effect's class in effects.cpp says what it
// models; reference/analysis.md lists them).
std::vector<std::string> effect_names();

// An effect with its values: the building block of an extended model.
struct AppliedEffect {
  const Effect* effect = nullptr;
  std::vector<double> values;
};

// How one run is evaluated under these effects (in their physical order): what a model that
// can carry the effects itself (the DEM, re-simulated) is given instead of the table's terms.
Plan plan_for(const stats::MeasuredDataset& data, std::size_t run, const std::vector<AppliedEffect>& effects);

// The specific draft (kN/cm) of one run under the baseline with its calibration and the
// effects. A layer splits the depth integral of the draft: with F(d, s) the baseline's draft
// at working depth d in soil of strength ratio s, a layer at z with ratio k gives
//   F(z, s) + F(d, k s) - F(z, k s)   for d > z,   F(d, s) otherwise,
// i.e. the increment of draft from each depth band dF/dd is taken at the strength of that band
// (an approximation: the failure wedge of the deep band reaches the surface through the upper
// soil, whose strength the increment ignores). Adhesion a model does not represent is added as
// the tangential adhesion on the face, horizontal component: a w d cot(rake).
double evaluate(const Baseline& baseline, const stats::MeasuredDataset& data, std::size_t run, std::span<const double> calibration,
                const std::vector<AppliedEffect>& effects);

// The added face adhesion force per cm of width, for a model without adhesion: kN/cm.
double face_adhesion_kN_per_cm(double adhesion_kPa, double depth_cm, double rake_deg);

}  // namespace draftlab::loop

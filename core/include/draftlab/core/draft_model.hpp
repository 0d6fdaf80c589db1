#pragma once
// The one interface every draft predictor satisfies: the analytical models in
// analysis/models and the DEM's tine scenario. analysis reads predictions through it and
// knows nothing of how a model computes them.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "draftlab/core/treatment.hpp"

namespace draftlab {

// Soil and soil-tool parameters. Defaults are the thesis's site (Table 5.1): wet bulk
// density 1322.5 kg/m3, in-situ cohesion 3 kPa, internal friction angle 10 deg, sandy clay
// (a fine texture for ASABE D497). The soil-steel friction angle and adhesion were not
// measured in the thesis; their defaults are documented assumptions (docs/reference/analysis.md, "Analytical
// models"): delta follows 2/3 of phi unless set (so a refit of phi carries it along), and
// adhesion is 0 (the closed loop adds it as an effect).
struct Soil {
  double bulk_density_kg_per_m3 = 1322.5;
  double cohesion_kPa = 3.0;
  double friction_angle_deg = 10.0;
  std::optional<double> soil_metal_friction_angle_deg;  // delta; unset: 2/3 of friction_angle_deg
  double adhesion_kPa = 0.0;
  double surcharge_kPa = 0.0;
  int texture_class = 1;  // ASABE D497: 1 fine, 2 medium, 3 coarse
  // Extra named parameters a model or an effect of the closed loop may read
  // (e.g. "hardpan_depth_cm"). Unknown names are ignored by models that do not use them.
  std::map<std::string, double> extra;

  // Unit weight gamma = rho g (the wedge models' weight term), in kN/m3.
  double unit_weight_kN_per_m3() const { return bulk_density_kg_per_m3 * 9.80665 / 1000.0; }
  double soil_metal_friction_deg() const {
    return soil_metal_friction_angle_deg.value_or(friction_angle_deg * 2.0 / 3.0);
  }
};

struct DraftPrediction {
  double draft_kN = 0.0;
  std::optional<double> draft_ci_low_kN;
  std::optional<double> draft_ci_high_kN;
  // Model-specific diagnostics (N-factors, failure angle, critical depth, ...), reported as columns.
  std::map<std::string, double> details;
};

// A model that ran but has no figure for this treatment (a DEM pass whose draft never
// steadied): that treatment's prediction is not ready, says why, and others can go on.
struct PredictionNotReady : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class DraftModel {
 public:
  virtual ~DraftModel() = default;
  virtual std::string name() const = 0;
  // Throws InputError for a treatment outside what the model can represent and
  // PredictionNotReady for one it computed without reaching a figure; never returns a number
  // it did not compute.
  virtual DraftPrediction predict(const Treatment& treatment, const Soil& soil) const = 0;
};

}  // namespace draftlab

#pragma once
// The model the loop extends. Two kinds:
//  - a DraftModel (an analytical model, or the DEM through the same interface) with its Soil:
//    it can be re-run at another working depth and with another soil, so effects enter it
//    in its equations;
//  - a table of predictions (the thesis's EDEM column, or any predicted file): nothing can be
//    re-run, so a working depth other than the nominal one is read off the table's own
//    depth curve for the same speed and rake (log-log interpolation between its depth levels,
//    the end segments extrapolated), and a soil-strength ratio scales the prediction.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/stats/measured_dataset.hpp"
#include "draftlab/loop/parameter.hpp"

namespace draftlab::loop {

// What an extended model asks of the baseline for one run.
struct BaselineQuery {
  double working_depth_cm = 0.0;
  // Multiplies the soil's Mohr-Coulomb shear strength tau = c + sigma tan(phi), i.e. both the
  // cohesion and tan(phi) (a prediction table: the prediction itself).
  double strength_ratio = 1.0;
  double adhesion_kPa = 0.0;  // soil-steel adhesion on the tool face, added to the soil's
};

class Baseline {
 public:
  virtual ~Baseline() = default;
  virtual std::string name() const = 0;
  // The declared soil-strength parameters the calibration stage refits, with their bounds
  // and the values as given (the model's soil; a table: strength_scale = 1).
  virtual const std::vector<ParameterSpec>& calibration() const = 0;
  // How calibration changes the model, for the report.
  virtual std::string calibration_meaning() const = 0;
  // Specific draft (kN/cm) of run `run` of the dataset the baseline was made for.
  virtual double specific_draft(std::size_t run, const BaselineQuery& query, std::span<const double> calibration) const = 0;
  // Whether the model's equations carry soil-tool adhesion (otherwise the loop adds the
  // adhesion force on the tool face itself).
  virtual bool represents_adhesion() const = 0;
  virtual double bulk_density_kg_per_m3() const = 0;
};

// A model re-run with cohesion_kPa and friction_angle_deg as calibration parameters.
// Whether it represents adhesion is found by asking it: a draft that does not change when
// the adhesion does means it does not.
std::unique_ptr<Baseline> model_baseline(std::shared_ptr<const DraftModel> model, Soil soil, const stats::MeasuredDataset& data);

// The runs' predicted_kN_per_cm with one calibration parameter, strength_scale. Throws
// InputError naming the run's line when a run has no prediction.
std::unique_ptr<Baseline> table_baseline(const stats::MeasuredDataset& data, std::string name);

}  // namespace draftlab::loop

#include "draftlab/loop/baseline.hpp"

#include <cmath>
#include <map>
#include <tuple>

#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"

namespace draftlab::loop {

namespace {

class ModelBaseline final : public Baseline {
 public:
  ModelBaseline(std::shared_ptr<const DraftModel> model, Soil soil, const Dataset& data)
      : model_(std::move(model)), soil_(std::move(soil)) {
    for (const auto& r : data.runs) treatments_.push_back(r.treatment);
    calibration_ = {
        {"cohesion_kPa", "kPa", 0.01, std::max(60.0, 10.0 * soil_.cohesion_kPa), soil_.cohesion_kPa, {}},
        {"friction_angle_deg", "deg", 0.0, 40.0, soil_.friction_angle_deg, {}},
    };
    if (!treatments_.empty()) {
      Soil with = soil_;
      with.adhesion_kPa += 20.0;
      const Treatment& t = treatments_.front();
      adhesion_ = std::abs(model_->predict(t, with).draft_kN - model_->predict(t, soil_).draft_kN) > 1e-12;
    }
  }
  std::string name() const override { return model_->name(); }
  const std::vector<ParameterSpec>& calibration() const override { return calibration_; }
  std::string calibration_meaning() const override {
    return "the soil's cohesion and internal friction angle refitted in the model's equations";
  }
  double specific_draft(std::size_t run, const BaselineQuery& q, std::span<const double> cal) const override {
    Soil s = soil_;
    s.cohesion_kPa = cal[0] * q.strength_ratio;
    const double tan_phi = std::tan(units::deg_to_rad(cal[1])) * q.strength_ratio;
    s.friction_angle_deg = units::rad_to_deg(std::atan(tan_phi));
    s.adhesion_kPa += q.adhesion_kPa;
    Treatment t = treatments_.at(run);
    t.attained_depth_cm = q.working_depth_cm;
    return model_->predict(t, s).draft_kN / t.width_cm;
  }
  bool represents_adhesion() const override { return adhesion_; }
  double bulk_density_kg_per_m3() const override { return soil_.bulk_density_kg_per_m3; }

 private:
  std::shared_ptr<const DraftModel> model_;
  Soil soil_;
  std::vector<Treatment> treatments_;
  std::vector<ParameterSpec> calibration_;
  bool adhesion_ = false;
};

// Draft against depth for one speed, rake and width: the mean prediction at each depth level.
using Curve = std::map<double, double>;

double interpolate(const Curve& curve, double depth_cm) {
  // One level: specific draft of a narrow tine grows about with the square of depth (the
  // weight and side-crescent terms of McKyes-Ali dominate), the assumption used then.
  if (curve.size() == 1) {
    const auto& [d0, f0] = *curve.begin();
    return f0 * (depth_cm / d0) * (depth_cm / d0);
  }
  auto hi = curve.lower_bound(depth_cm);
  if (hi == curve.end()) --hi;
  if (hi == curve.begin()) ++hi;
  auto lo = std::prev(hi);
  const auto [d0, f0] = *lo;
  const auto [d1, f1] = *hi;
  if (f0 > 0.0 && f1 > 0.0) {
    const double u = std::log(depth_cm / d0) / std::log(d1 / d0);
    return std::exp(std::log(f0) + u * (std::log(f1) - std::log(f0)));
  }
  return f0 + (depth_cm - d0) / (d1 - d0) * (f1 - f0);
}

class TableBaseline final : public Baseline {
 public:
  TableBaseline(const Dataset& data, std::string name) : name_(std::move(name)) {
    std::map<std::tuple<double, double, double>, std::map<double, std::pair<double, int>>> sums;
    for (const auto& r : data.runs) {
      if (!r.predicted_kN_per_cm)
        throw InputError({data.file, r.line, "predicted_kN_per_cm"}, "the run has no prediction");
      auto& cell = sums[{r.treatment.speed_kph, r.treatment.rake_deg, r.treatment.width_cm}][r.treatment.depth_cm];
      cell.first += *r.predicted_kN_per_cm;
      cell.second += 1;
    }
    std::map<std::tuple<double, double, double>, std::size_t> index;
    for (const auto& [key, levels] : sums) {
      Curve c;
      for (const auto& [d, s] : levels) c[d] = s.first / s.second;
      index[key] = curves_.size();
      curves_.push_back(std::move(c));
    }
    for (const auto& r : data.runs) {
      own_.push_back(*r.predicted_kN_per_cm);
      nominal_.push_back(r.treatment.depth_cm);
      curve_of_.push_back(index[{r.treatment.speed_kph, r.treatment.rake_deg, r.treatment.width_cm}]);
    }
    calibration_ = {{"strength_scale", "", 0.2, 5.0, 1.0, {}}};
  }
  std::string name() const override { return name_; }
  const std::vector<ParameterSpec>& calibration() const override { return calibration_; }
  std::string calibration_meaning() const override {
    return "a prediction table has no soil parameters to refit; a soil-strength scale multiplies every prediction";
  }
  double specific_draft(std::size_t run, const BaselineQuery& q, std::span<const double> cal) const override {
    double f = own_.at(run);
    if (q.working_depth_cm != nominal_[run]) {
      const Curve& c = curves_[curve_of_[run]];
      const double at_nominal = interpolate(c, nominal_[run]);
      f = at_nominal != 0.0 ? f * interpolate(c, q.working_depth_cm) / at_nominal : interpolate(c, q.working_depth_cm);
    }
    return f * q.strength_ratio * cal[0];
  }
  bool represents_adhesion() const override { return false; }
  double bulk_density_kg_per_m3() const override { return Soil{}.bulk_density_kg_per_m3; }

 private:
  std::string name_;
  std::vector<Curve> curves_;
  std::vector<double> own_, nominal_;
  std::vector<std::size_t> curve_of_;
  std::vector<ParameterSpec> calibration_;
};

}  // namespace

std::unique_ptr<Baseline> model_baseline(std::shared_ptr<const DraftModel> model, Soil soil, const Dataset& data) {
  return std::make_unique<ModelBaseline>(std::move(model), std::move(soil), data);
}

std::unique_ptr<Baseline> table_baseline(const Dataset& data, std::string name) {
  return std::make_unique<TableBaseline>(data, std::move(name));
}

}  // namespace draftlab::loop

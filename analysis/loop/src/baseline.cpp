#include "draftlab/loop/baseline.hpp"

#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"

namespace draftlab::loop {

namespace {

// A query a model answers the same whatever the run's block or replicate: the loop asks the
// same one many times (every block of a treatment, the steps of a fit that move only
// parameters outside the soil), and a wedge model that searches its failure angle costs tens
// of microseconds a call.
struct QueryKey {
  std::size_t group;
  double depth_cm, ratio, adhesion_kPa, c0, c1;
  bool operator==(const QueryKey&) const = default;
};
struct QueryHash {
  std::size_t operator()(const QueryKey& k) const {
    std::size_t h = std::hash<std::size_t>{}(k.group);
    for (double v : {k.depth_cm, k.ratio, k.adhesion_kPa, k.c0, k.c1})
      h ^= std::hash<double>{}(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
  }
};

class ModelBaseline final : public Baseline {
 public:
  ModelBaseline(std::shared_ptr<const DraftModel> model, Soil soil, const stats::MeasuredDataset& data)
      : model_(std::move(model)), soil_(std::move(soil)) {
    std::map<std::tuple<double, double, double>, std::size_t> groups;
    for (const auto& r : data.runs) {
      treatments_.push_back(r.treatment);
      const auto key = std::make_tuple(r.treatment.speed_kph, r.treatment.rake_deg, r.treatment.width_cm);
      group_.push_back(groups.emplace(key, groups.size()).first->second);
    }
    calibration_ = {
        {"cohesion_kPa", "kPa", 0.01, std::max(60.0, 10.0 * soil_.cohesion_kPa), soil_.cohesion_kPa, {}},
        {"friction_angle_deg", "deg", 0.0, 40.0, soil_.friction_angle_deg, {}},
    };
    if (!treatments_.empty()) {
      // Ask the model what it represents: a parameter that does not move the draft is not in it.
      const Treatment& t = treatments_.front();
      const double f0 = model_->predict(t, soil_).draft_kN;
      auto moves = [&](auto change) {
        Soil s = soil_;
        change(s);
        return std::abs(model_->predict(t, s).draft_kN - f0) > 1e-12 * std::max(1.0, std::abs(f0));
      };
      adhesion_ = moves([](Soil& s) { s.adhesion_kPa += 20.0; });
      strength_ = moves([](Soil& s) { s.cohesion_kPa *= 1.5; }) || moves([](Soil& s) { s.friction_angle_deg *= 1.2; });
    }
    if (!strength_) calibration_ = {{"strength_scale", "", 0.2, 5.0, 1.0, {}}};
  }
  std::string name() const override { return model_->name(); }
  const std::vector<ParameterSpec>& calibration() const override { return calibration_; }
  std::string calibration_meaning() const override {
    return strength_ ? "the soil's cohesion and internal friction angle refitted in the model's equations"
                     : "the model has no soil-strength parameters (its draft does not move with cohesion or friction "
                       "angle), so a strength scale multiplies its draft";
  }
  double specific_draft(std::size_t run, const BaselineQuery& q, std::span<const double> cal) const override {
    const QueryKey key{group_.at(run), q.working_depth_cm, q.strength_ratio, q.adhesion_kPa, cal[0],
                       cal.size() > 1 ? cal[1] : 0.0};
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    if (cache_.size() > 500000) cache_.clear();
    const double f = compute(run, q, cal);
    cache_.emplace(key, f);
    return f;
  }
  bool represents_adhesion() const override { return adhesion_; }
  double bulk_density_kg_per_m3() const override { return soil_.bulk_density_kg_per_m3; }

 private:
  double compute(std::size_t run, const BaselineQuery& q, std::span<const double> cal) const {
    if (!strength_) {
      Treatment t = treatments_.at(run);
      t.attained_depth_cm = q.working_depth_cm;
      Soil s = soil_;
      s.adhesion_kPa += q.adhesion_kPa;
      return model_->predict(t, s).draft_kN / t.width_cm * q.strength_ratio * cal[0];
    }
    Soil s = soil_;
    s.cohesion_kPa = cal[0] * q.strength_ratio;
    const double tan_phi = std::tan(units::deg_to_rad(cal[1])) * q.strength_ratio;
    s.friction_angle_deg = units::rad_to_deg(std::atan(tan_phi));
    s.adhesion_kPa += q.adhesion_kPa;
    Treatment t = treatments_.at(run);
    t.attained_depth_cm = q.working_depth_cm;
    return model_->predict(t, s).draft_kN / t.width_cm;
  }

  std::shared_ptr<const DraftModel> model_;
  Soil soil_;
  std::vector<Treatment> treatments_;
  std::vector<std::size_t> group_;  // same speed, rake and width: same answers
  std::vector<ParameterSpec> calibration_;
  // Not thread-safe: a baseline serves one loop at a time.
  mutable std::unordered_map<QueryKey, double, QueryHash> cache_;
  bool adhesion_ = false;
  bool strength_ = true;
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
  TableBaseline(const stats::MeasuredDataset& data, std::string name) : name_(std::move(name)) {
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

std::unique_ptr<Baseline> model_baseline(std::shared_ptr<const DraftModel> model, Soil soil, const stats::MeasuredDataset& data) {
  return std::make_unique<ModelBaseline>(std::move(model), std::move(soil), data);
}

std::unique_ptr<Baseline> table_baseline(const stats::MeasuredDataset& data, std::string name) {
  return std::make_unique<TableBaseline>(data, std::move(name));
}

}  // namespace draftlab::loop

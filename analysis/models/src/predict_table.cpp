#include "draftlab/models/predict_table.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"

namespace draftlab::models {

std::vector<PredictedRow> predict_table(const DraftModel& model, const std::vector<Treatment>& treatments,
                                        const Soil& soil, bool keep_not_ready) {
  std::map<std::string, PredictedRow> cache;
  std::vector<PredictedRow> out;
  out.reserve(treatments.size());
  for (const auto& t : treatments) {
    char depth[32];
    std::snprintf(depth, sizeof depth, "|%.9g", t.working_depth_cm());
    const std::string key = treatment_key(t, true) + depth;
    auto it = cache.find(key);
    if (it == cache.end()) {
      PredictedRow one{t, {}, std::nullopt};
      try {
        one.prediction = model.predict(t, soil);
      } catch (const PredictionNotReady& e) {
        if (!keep_not_ready) throw;
        one.not_ready = e.what();
      }
      it = cache.emplace(key, std::move(one)).first;
    }
    out.push_back({t, it->second.prediction, it->second.not_ready});
  }
  return out;
}

PowerFigures power_figures(double draft_kN, const Treatment& treatment, const PowerAssumptions& power) {
  if (!(power.power_delivery_efficiency > 0.0 && power.power_delivery_efficiency <= 1.0))
    throw InputError({"", std::nullopt, "power_delivery_efficiency"}, "must be in (0, 1]");
  if (power.tractor_pto_kW && !(*power.tractor_pto_kW > 0.0))
    throw InputError({"", std::nullopt, "tractor_pto_kW"}, "must be a positive power in kW");
  PowerFigures f;
  f.drawbar_power_kW = units::drawbar_power_kW(draft_kN, treatment.speed_kph);
  f.pto_power_kW = f.drawbar_power_kW / power.power_delivery_efficiency;
  f.work_rate_ha_per_h = units::cm_to_m(treatment.width_cm) * treatment.speed_kph / 10.0;
  if (f.work_rate_ha_per_h > 0.0) {
    f.drawbar_energy_kWh_per_ha = f.drawbar_power_kW / f.work_rate_ha_per_h;
    f.pto_energy_kWh_per_ha = f.pto_power_kW / f.work_rate_ha_per_h;
  }
  if (power.tractor_pto_kW) f.tractor_share = f.pto_power_kW / *power.tractor_pto_kW;
  return f;
}

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string number(const std::optional<double>& v) { return v ? number(*v) : ""; }

}  // namespace

void write_predictions_csv(std::ostream& out, const std::string& model_name,
                           const std::vector<PredictedRow>& rows, const PowerAssumptions& power) {
  std::set<std::string> detail_names;
  bool has_ci = false;
  bool any_not_ready = false;
  for (const auto& r : rows) {
    any_not_ready = any_not_ready || r.not_ready;
    for (const auto& [k, v] : r.prediction.details) detail_names.insert(k);
    has_ci = has_ci || r.prediction.draft_ci_low_kN || r.prediction.draft_ci_high_kN;
  }
  out << "block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm,predicted_kN,model,width_cm,working_depth_cm";
  if (has_ci) out << ",predicted_low_kN,predicted_high_kN";
  for (const auto& k : detail_names) out << ',' << csv::escape(k);
  out << ",drawbar_power_kW,pto_power_kW,work_rate_ha_per_h,drawbar_energy_kWh_per_ha,pto_energy_kWh_per_ha";
  if (power.tractor_pto_kW) out << ",tractor_share";
  if (any_not_ready) out << ",not_ready";
  out << '\n';
  for (const auto& r : rows) {
    const auto& t = r.treatment;
    const auto& p = r.prediction;  // empty when not ready: no interval, no details
    // A row that is not ready keeps its treatment and model; every figure is empty.
    const bool ready = !r.not_ready;
    const PowerFigures f = power_figures(p.draft_kN, t, power);  // of a zero draft when not ready: not written
    const auto figure = [&](auto value) { return ready ? number(value) : std::string(); };
    out << (t.block > 0 ? std::to_string(t.block) : "") << ',' << number(t.speed_kph) << ','
        << number(t.rake_deg) << ',' << number(t.depth_cm) << ','
        << figure(units::specific_draft_kN_per_cm(p.draft_kN, t.width_cm)) << ',' << figure(p.draft_kN) << ','
        << csv::escape(model_name) << ',' << number(t.width_cm) << ',' << number(t.working_depth_cm());
    if (has_ci) out << ',' << number(p.draft_ci_low_kN) << ',' << number(p.draft_ci_high_kN);
    for (const auto& k : detail_names) {
      auto it = p.details.find(k);
      out << ',' << (it == p.details.end() ? "" : number(it->second));
    }
    out << ',' << figure(f.drawbar_power_kW) << ',' << figure(f.pto_power_kW) << ','
        << figure(f.work_rate_ha_per_h) << ',' << figure(f.drawbar_energy_kWh_per_ha) << ','
        << figure(f.pto_energy_kWh_per_ha);
    if (power.tractor_pto_kW) out << ',' << figure(f.tractor_share);
    if (any_not_ready) out << ',' << (ready ? "" : csv::escape(*r.not_ready));
    out << '\n';
  }
}

ErrorSummary summarise_errors(const std::vector<double>& measured, const std::vector<double>& predicted) {
  if (measured.size() != predicted.size() || measured.empty())
    throw std::invalid_argument(
        "error summary needs equally many measured and predicted values, at least one");
  ErrorSummary s;
  s.n = measured.size();
  double mean = 0.0;
  double mean_p = 0.0;
  for (std::size_t i = 0; i < s.n; ++i) {
    mean += measured[i];
    mean_p += predicted[i];
  }
  mean /= static_cast<double>(s.n);
  mean_p /= static_cast<double>(s.n);
  double ss_p = 0.0;
  double cross = 0.0;
  double ss_res = 0.0;
  double ss_tot = 0.0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double e = predicted[i] - measured[i];
    ss_res += e * e;
    s.mae += std::abs(e);
    s.bias += e;
    ss_tot += (measured[i] - mean) * (measured[i] - mean);
    ss_p += (predicted[i] - mean_p) * (predicted[i] - mean_p);
    cross += (measured[i] - mean) * (predicted[i] - mean_p);
  }
  const double n = static_cast<double>(s.n);
  s.rmse = std::sqrt(ss_res / n);
  s.mae /= n;
  s.bias /= n;
  s.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : std::nan("");
  s.correlation = ss_tot > 0.0 && ss_p > 0.0 ? cross / std::sqrt(ss_tot * ss_p) : std::nan("");
  return s;
}

}  // namespace draftlab::models

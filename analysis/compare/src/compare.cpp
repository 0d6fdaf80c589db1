#include "draftlab/compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "draftlab/report/number.hpp"

namespace draftlab::compare {

namespace {

std::string describe_levels(const Treatment& t) { return stats::describe_levels(t); }

std::string lines_text(const std::vector<long>& lines) {
  std::string s = lines.size() == 1 ? "line " : "lines ";
  for (std::size_t i = 0; i < lines.size(); ++i) s += (i ? ", " : "") + std::to_string(lines[i]);
  return s;
}

std::string mismatch_summary(const std::vector<Mismatch>& mismatches) {
  constexpr std::size_t kShown = 30;
  std::string s = "the predictions do not match the measured treatments (" +
                  std::to_string(mismatches.size()) +
                  (mismatches.size() == 1 ? " treatment" : " treatments") + "):";
  for (std::size_t i = 0; i < mismatches.size() && i < kShown; ++i)
    s += "\n  " +
         format_input_error({mismatches[i].where.file, mismatches[i].where.line, ""}, mismatches[i].message);
  if (mismatches.size() > kShown) s += "\n  ... and " + std::to_string(mismatches.size() - kShown) + " more";
  return s;
}

InputLocation first_where(const std::vector<Mismatch>& mismatches) {
  return mismatches.empty() ? InputLocation{} : mismatches.front().where;
}

}  // namespace

std::optional<double> predicted_for(const Predictions& predictions, const Treatment& treatment) {
  if (const auto* p = predictions.find(treatment)) return p->predicted_kN_per_cm;
  return std::nullopt;
}

std::string prediction_text(const Predictions& predictions, const Treatment& treatment) {
  const auto v = predicted_for(predictions, treatment);
  return v ? "predicted " + report::fixed(*v, 3) + " kN/cm" : "no prediction for this treatment";
}

double difference_kN_per_cm(double measured_kN_per_cm, double predicted_kN_per_cm) {
  return measured_kN_per_cm - predicted_kN_per_cm;
}

std::optional<double> difference_percent(double measured_kN_per_cm, double predicted_kN_per_cm) {
  if (predicted_kN_per_cm == 0.0) return std::nullopt;
  return 100.0 * difference_kN_per_cm(measured_kN_per_cm, predicted_kN_per_cm) / predicted_kN_per_cm;
}

std::string run_difference_text(double measured_kN_per_cm, std::optional<double> predicted_kN_per_cm) {
  std::string s = "measured " + report::fixed(measured_kN_per_cm, 3) + " kN/cm, ";
  if (!predicted_kN_per_cm) return s + "no prediction for this treatment";
  s += "predicted " + report::fixed(*predicted_kN_per_cm, 3) + " kN/cm, ";
  s += "difference " + report::signed_fixed(difference_kN_per_cm(measured_kN_per_cm, *predicted_kN_per_cm), 3) + " kN/cm";
  if (const auto pct = difference_percent(measured_kN_per_cm, *predicted_kN_per_cm))
    s += " (" + report::signed_fixed(*pct, 1) + " %)";
  return s;
}

MismatchError::MismatchError(std::vector<Mismatch> mismatches)
    : InputError(first_where(mismatches), mismatch_summary(mismatches)), mismatches_(std::move(mismatches)) {}

Comparison join(const stats::MeasuredDataset& measured, const Predictions& predictions) {
  Comparison c{measured.file, predictions.file(), {}, predictions.model()};
  // Treatments (all factor levels but the block) without a prediction, with their lines.
  std::map<std::string, std::pair<Treatment, std::vector<long>>> missing;
  std::vector<std::string> missing_order;
  std::set<const Prediction*> used;
  for (const auto& run : measured.runs) {
    const Prediction* p = predictions.find(run.treatment);
    if (!p) {
      const std::string key = treatment_key(run.treatment, true);
      auto [it, fresh] = missing.try_emplace(key, run.treatment, std::vector<long>{});
      if (fresh) missing_order.push_back(key);
      it->second.second.push_back(run.line);
      continue;
    }
    used.insert(p);
    c.pairs.push_back({run, *p});
  }
  std::vector<Mismatch> mismatches;
  for (const auto& key : missing_order) {
    auto [t, lines] = missing.at(key);
    t.block = 0;
    mismatches.push_back(
        {{measured.file, lines.front(), ""},
         lines,
         describe_levels(t) + " (" + lines_text(lines) + ") has no prediction in " + predictions.file()});
  }
  for (const auto& p : predictions.rows())
    if (!used.count(&p))
      mismatches.push_back(
          {{predictions.file(), p.line, ""},
           {p.line},
           describe_levels(p.treatment) + " is predicted but has no measured run in " + measured.file});
  if (!mismatches.empty()) throw MismatchError(std::move(mismatches));
  return c;
}

std::vector<TreatmentSummary> per_treatment(const Comparison& comparison) {
  using Levels = std::tuple<double, double, double, double>;
  std::map<Levels, std::vector<const Pair*>> cells;
  for (const auto& pair : comparison.pairs) {
    const auto& t = pair.run.treatment;
    cells[{t.speed_kph, t.rake_deg, t.depth_cm, t.width_cm}].push_back(&pair);
  }
  std::vector<TreatmentSummary> out;
  out.reserve(cells.size());
  for (const auto& [levels, pairs] : cells) {
    TreatmentSummary s;
    s.treatment = pairs.front()->run.treatment;
    s.treatment.block = 0;
    s.treatment.replicate = 1;
    s.treatment.attained_depth_cm.reset();
    s.treatment.run_time_s.reset();
    s.runs = pairs.size();
    double sum_m = 0.0, sum_p = 0.0;
    for (const auto* p : pairs) {
      sum_m += p->run.measured_kN_per_cm;
      sum_p += p->prediction.predicted_kN_per_cm;
    }
    const double n = static_cast<double>(pairs.size());
    s.measured_mean_kN_per_cm = sum_m / n;
    s.predicted_kN_per_cm = sum_p / n;
    if (pairs.size() > 1) {
      double ss = 0.0;
      for (const auto* p : pairs) ss += std::pow(p->run.measured_kN_per_cm - s.measured_mean_kN_per_cm, 2);
      s.measured_sd_kN_per_cm = std::sqrt(ss / (n - 1.0));
    }
    s.difference_kN_per_cm = difference_kN_per_cm(s.measured_mean_kN_per_cm, s.predicted_kN_per_cm);
    s.difference_percent = difference_percent(s.measured_mean_kN_per_cm, s.predicted_kN_per_cm);
    out.push_back(s);
  }
  return out;
}

}  // namespace draftlab::compare

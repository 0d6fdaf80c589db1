#include "draftlab/loop/loop.hpp"

#include <algorithm>
#include <Eigen/Dense>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "draftlab/core/error.hpp"
#include "draftlab/report/number.hpp"
#include "draftlab/loop/fit.hpp"

namespace draftlab::loop {

namespace {


// All combinations of each parameter's starts (its initial value and its other starts, and in
// the wide range its wide starts), inside the bounds fitted.
std::vector<std::vector<double>> start_grid(const std::vector<ParameterSpec>& specs, bool wide) {
  std::vector<std::vector<double>> grid = {{}};
  for (const auto& s : specs) {
    std::vector<double> values;
    auto add = [&](double v) {
      v = std::clamp(v, s.fit_lower(wide), s.fit_upper(wide));
      if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
    };
    add(s.initial);
    for (double v : s.other_starts) add(v);
    if (wide)
      for (double v : s.wide_starts) add(v);
    std::vector<std::vector<double>> next;
    for (const auto& g : grid)
      for (double v : values) {
        auto row = g;
        row.push_back(v);
        next.push_back(std::move(row));
      }
    grid = std::move(next);
  }
  return grid;
}

// The residual sum of squares with the Huber loss beyond tau: r^2 inside, 2 tau |r| - tau^2
// outside, so an outlier counts in proportion to its size, not its square.
double huber_ss(const std::vector<double>& residuals, double tau) {
  double s = 0.0;
  for (double r : residuals) s += std::abs(r) <= tau ? r * r : 2.0 * tau * std::abs(r) - tau * tau;
  return s;
}

constexpr double kScoreTau = 2.5;  // robust sigmas where the scores' loss turns linear

std::vector<double> residuals_of(const stats::MeasuredDataset& data, const std::vector<double>& predicted) {
  std::vector<double> r(predicted.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = data.runs[i].measured_kN_per_cm - predicted[i];
  return r;
}

double aicc(double ss, std::size_t n, std::size_t k) {
  const double nn = static_cast<double>(n), kk = static_cast<double>(k);
  const double correction = nn - kk - 1.0 > 0.0 ? 2.0 * kk * (kk + 1.0) / (nn - kk - 1.0) : std::numeric_limits<double>::infinity();
  return nn * std::log(std::max(ss, 1e-300) / nn) + 2.0 * kk + correction;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

// Fits models made of the baseline, its calibration (when calibrating) and a set of effects.
class StageFitter {
 public:
  StageFitter(const stats::MeasuredDataset& data, const Baseline& baseline, std::vector<std::size_t> folds, bool calibrate,
              bool exact_cv)
      : data_(data), baseline_(baseline), folds_(std::move(folds)), calibrate_(calibrate), exact_cv_(exact_cv) {
    for (const auto& r : data.runs) response_.push_back(r.measured_kN_per_cm);
    n_folds_ = folds_.empty() ? 0 : *std::max_element(folds_.begin(), folds_.end()) + 1;
  }

  // warm: the stage this one extends; its fitted values start the shared parameters.
  // wide: the effects' parameters in their wide ranges (ParameterSpec), to tell when the data
  // want values no soil or instrument has.
  Stage fit(const std::vector<const Effect*>& effects, const std::string& label, const Stage* warm,
            bool wide = false) const {
    std::vector<ParameterSpec> specs;
    if (calibrate_) specs = baseline_.calibration();
    for (const auto* e : effects) specs.insert(specs.end(), e->parameters().begin(), e->parameters().end());

    Stage st;
    st.label = label;
    st.n_parameters = specs.size();
    const PredictFn predict = [&](std::span<const double> theta, std::span<const std::size_t> rows,
                                  std::vector<double>& out) { predict_rows(effects, theta, rows, out); };
    std::vector<std::size_t> all(data_.runs.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;

    if (specs.empty()) {
      predict({}, all, st.predicted);
      st.cv_predicted = st.predicted;
      fill(st, effects, {}, {}, {});
      return st;
    }

    FitProblem problem;
    problem.predict = predict;
    problem.response = &response_;
    problem.rows = all;
    for (const auto& s : specs) {
      problem.lower.push_back(s.fit_lower(wide));
      problem.upper.push_back(s.fit_upper(wide));
    }
    problem.starts = starts(effects, specs, warm, wide);
    const FitResult full = loop::fit(problem);
    predict(full.theta, all, st.predicted);

    // Cross-validation: the fit without each fold, then the fold predicted. Exact: a refit from
    // the full fit. One-step (default): one Gauss-Newton step from the full fit on the
    // training rows with the full fit's Jacobian and Huber weights, the parameters clamped to
    // their bounds (the infinitesimal-jackknife approximation; it needs no new model runs for
    // the fit, which matters for models that cost tens of microseconds a call).
    st.cv_predicted.assign(all.size(), 0.0);
    const std::size_t m = specs.size();
    for (std::size_t f = 0; f < n_folds_; ++f) {
      std::vector<std::size_t> held, train;
      for (std::size_t i = 0; i < all.size(); ++i) (folds_[i] == f ? held : train).push_back(i);
      if (held.empty()) continue;
      std::vector<double> theta_f;
      if (exact_cv_ || full.jacobian.size() != all.size() * m) {
        FitProblem p = problem;
        p.rows = train;
        p.starts = {full.theta};
        p.initial_scale = full.scale;
        theta_f = loop::fit(p).theta;
      } else {
        theta_f = one_step(full, train, problem, predict);
      }
      std::vector<double> out;
      predict(theta_f, held, out);
      for (std::size_t k = 0; k < held.size(); ++k) st.cv_predicted[held[k]] = out[k];
    }
    fill(st, effects, specs, full.theta, full);
    return st;
  }

 private:
  // The step is halved until the training rows' weighted SS falls (at most four times), so a
  // strongly nonlinear parameter cannot overshoot.
  static std::vector<double> one_step(const FitResult& full, const std::vector<std::size_t>& train, const FitProblem& problem,
                                      const PredictFn& predict) {
    const std::size_t n = problem.rows.size(), m = full.theta.size();
    Eigen::Map<const Eigen::MatrixXd> J(full.jacobian.data(), static_cast<long>(n), static_cast<long>(m));
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<long>(m), static_cast<long>(m));
    Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<long>(m));
    for (auto i : train) {
      const auto row = J.row(static_cast<long>(i));
      A.noalias() += full.weights[i] * row.transpose() * row;
      g.noalias() += full.weights[i] * full.residuals[i] * row.transpose();
    }
    for (long j = 0; j < A.rows(); ++j) A(j, j) += 1e-10 * std::max(A(j, j), 1e-300);
    const Eigen::VectorXd delta = A.completeOrthogonalDecomposition().solve(g);
    auto weighted_ss = [&](const std::vector<double>& theta) {
      std::vector<double> out;
      predict(theta, train, out);
      double ss = 0.0;
      for (std::size_t k = 0; k < train.size(); ++k) {
        const double r = (*problem.response)[train[k]] - out[k];
        ss += full.weights[train[k]] * r * r;
      }
      return std::isfinite(ss) ? ss : std::numeric_limits<double>::infinity();
    };
    double ss0 = 0.0;
    for (auto i : train) ss0 += full.weights[i] * full.residuals[i] * full.residuals[i];
    double step = 1.0;
    for (int halving = 0; halving < 5; ++halving, step *= 0.5) {
      std::vector<double> theta = full.theta;
      for (std::size_t j = 0; j < m; ++j)
        theta[j] = std::clamp(theta[j] + step * delta(static_cast<long>(j)), problem.lower[j], problem.upper[j]);
      double ss = std::numeric_limits<double>::infinity();
      try {
        ss = weighted_ss(theta);
      } catch (const std::exception&) {
      }
      if (ss <= ss0) return theta;
    }
    return full.theta;
  }

  void predict_rows(const std::vector<const Effect*>& effects, std::span<const double> theta,
                    std::span<const std::size_t> rows, std::vector<double>& out) const {
    std::vector<double> cal;
    std::size_t at = 0;
    for (const auto& s : baseline_.calibration()) cal.push_back(calibrate_ ? theta[at++] : s.initial);
    std::vector<AppliedEffect> applied;
    for (const auto* e : effects) {
      const std::size_t k = e->parameters().size();
      applied.push_back({e, std::vector<double>(theta.begin() + static_cast<long>(at), theta.begin() + static_cast<long>(at + k))});
      at += k;
    }
    out.resize(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) out[i] = evaluate(baseline_, data_, rows[i], cal, applied);
  }

  std::vector<std::vector<double>> starts(const std::vector<const Effect*>& effects,
                                          const std::vector<ParameterSpec>& specs, const Stage* warm, bool wide) const {
    // Parameters the warm stage fitted start at its values; new effects at each of their starts.
    // The calibration starts both where the stage being extended left it and at the declared
    // soil: a calibration that ran to a bound to mimic the missing effect is a poor start.
    std::vector<double> warm_cal, declared_cal;
    if (calibrate_) {
      for (std::size_t j = 0; j < baseline_.calibration().size(); ++j) {
        declared_cal.push_back(baseline_.calibration()[j].initial);
        warm_cal.push_back(warm && j < warm->calibration.size() ? warm->calibration[j].value : declared_cal.back());
      }
    }
    std::vector<std::vector<double>> grid = {warm_cal};
    if (warm_cal != declared_cal) grid.push_back(declared_cal);
    for (const auto* e : effects) {
      const std::vector<FittedParameter>* known = nullptr;
      if (warm)
        for (const auto& [name, params] : warm->effects)
          if (name == e->name()) known = &params;
      std::vector<std::vector<double>> values;
      if (known) {
        std::vector<double> v;
        for (const auto& p : *known) v.push_back(p.value);
        values.push_back(v);
      } else {
        values = start_grid(e->parameters(), wide);
      }
      std::vector<std::vector<double>> next;
      for (const auto& g : grid)
        for (const auto& v : values) {
          auto row = g;
          row.insert(row.end(), v.begin(), v.end());
          next.push_back(std::move(row));
        }
      grid = std::move(next);
    }
    (void)specs;
    return grid;
  }

  void fill(Stage& st, const std::vector<const Effect*>& effects, const std::vector<ParameterSpec>& specs,
            const std::vector<double>& theta, const std::optional<FitResult>& result) const {
    std::size_t at = 0;
    std::vector<double> wald_se;
    if (result) {
      std::vector<bool> held(specs.size());
      for (std::size_t j = 0; j < specs.size(); ++j) held[j] = !std::isfinite(specs[j].null_value);
      wald_se = standard_errors_holding(*result, held);
    }
    auto take = [&](std::size_t count) {
      std::vector<FittedParameter> out;
      for (std::size_t k = 0; k < count; ++k, ++at)
        out.push_back({specs[at].name, specs[at].unit, theta[at], result->standard_error[at], wald_se[at], result->at_bound[at]});
      return out;
    };
    if (calibrate_ && !specs.empty()) st.calibration = take(baseline_.calibration().size());
    for (const auto* e : effects) st.effects.emplace_back(e->name(), specs.empty() ? std::vector<FittedParameter>{} : take(e->parameters().size()));
    st.metrics = metrics_of(data_, st.predicted, st.cv_predicted);
    const auto r = residuals_of(data_, st.predicted);
    st.scale = robust_scale(r);
  }

  const stats::MeasuredDataset& data_;
  const Baseline& baseline_;
  std::vector<std::size_t> folds_;
  std::size_t n_folds_ = 0;
  bool calibrate_;
  bool exact_cv_;
  std::vector<double> response_;
};

struct Candidate {
  const Effect* effect = nullptr;
  Stage stage;
  bool wide = false;  // fitted in the wide ranges
  double p = 1.0, aicc_current = 0.0, aicc = 0.0;
  double score = 0.0;  // robust cross-validated RMSE at the round's common clip
  double wald_z = 0.0;  // largest |value - null| / se of the effect's parameters
  bool pays = false;
};

// "strength_ratio = 0.61 outside [1, 5]" for each of the stage's parameters beyond its
// plausible range; empty when all are inside.
std::string outside_range(const Candidate& c) {
  std::string out;
  for (const auto& [name, params] : c.stage.effects) {
    for (std::size_t j = 0; j < params.size(); ++j) {
      const ParameterSpec* spec = nullptr;
      if (name == c.effect->name() && j < c.effect->parameters().size()) spec = &c.effect->parameters()[j];
      if (!spec || spec->plausible(params[j].value)) continue;
      out += (out.empty() ? "" : ", ") + name + "." + params[j].name + " = " + report::significant(params[j].value, 4) +
             " outside [" + report::significant(spec->lower) + ", " + report::significant(spec->upper) + "]";
    }
  }
  return out;
}

std::string pay_summary(const Candidate& c, double current_score) {
  return "cross-validated error " + report::significant(current_score, 4) + " -> " + report::significant(c.score, 4) +
         " kN/cm (robust), p = " + report::significant(c.p, 3) + ", AICc change " +
         report::signed_significant(c.aicc - c.aicc_current, 3) +
         ", parameter " + report::significant(c.wald_z, 3) + " se from no effect";
}

}  // namespace

std::vector<double> residuals(const stats::MeasuredDataset& data, const std::vector<double>& predicted) {
  return residuals_of(data, predicted);
}

std::vector<Plan> final_plans(const LoopResult& result, const stats::MeasuredDataset& data, const Baseline& baseline) {
  const auto library = effect_library(data, baseline);
  std::vector<AppliedEffect> applied;
  for (const auto& [name, params] : result.after.effects)
    for (const auto& e : library)
      if (e->name() == name) {
        AppliedEffect a{e.get(), {}};
        for (const auto& p : params) a.values.push_back(p.value);
        applied.push_back(std::move(a));
      }
  std::vector<Plan> out;
  for (std::size_t i = 0; i < data.runs.size(); ++i) out.push_back(plan_for(data, i, applied));
  return out;
}

std::vector<ResidualCell> residual_table(const stats::MeasuredDataset& data, const std::vector<double>& residuals_kN_per_cm) {
  std::map<std::tuple<double, double, double>, std::vector<double>> cells;
  for (std::size_t i = 0; i < data.runs.size(); ++i) {
    const auto& t = data.runs[i].treatment;
    cells[{t.speed_kph, t.rake_deg, t.depth_cm}].push_back(residuals_kN_per_cm[i]);
  }
  std::vector<ResidualCell> out;
  for (const auto& [key, values] : cells) {
    ResidualCell c;
    std::tie(c.speed_kph, c.rake_deg, c.depth_cm) = key;
    c.runs = values.size();
    for (double v : values) c.mean_kN_per_cm += v / static_cast<double>(values.size());
    if (values.size() > 1) {
      double ss = 0.0;
      for (double v : values) ss += (v - c.mean_kN_per_cm) * (v - c.mean_kN_per_cm);
      c.sd_kN_per_cm = std::sqrt(ss / static_cast<double>(values.size() - 1));
    }
    out.push_back(c);
  }
  return out;
}

std::vector<std::size_t> folds_for(const stats::MeasuredDataset& data, std::size_t k_folds, std::string* description) {
  const auto blocks = data.blocks();
  std::vector<std::size_t> folds(data.runs.size());
  if (blocks.size() >= 3) {
    std::map<int, std::size_t> index;
    for (std::size_t b = 0; b < blocks.size(); ++b) index[blocks[b]] = b;
    for (std::size_t i = 0; i < folds.size(); ++i) folds[i] = index[data.runs[i].treatment.block];
    if (description) *description = "leave one block out (" + std::to_string(blocks.size()) + " folds)";
  } else {
    const std::size_t k = std::max<std::size_t>(2, std::min(k_folds, data.runs.size()));
    for (std::size_t i = 0; i < folds.size(); ++i) folds[i] = i % k;
    if (description) *description = std::to_string(k) + "-fold (run i in fold i mod " + std::to_string(k) + ")";
  }
  return folds;
}

Metrics metrics_of(const stats::MeasuredDataset& data, const std::vector<double>& predicted, const std::vector<double>& cv_predicted) {
  const double n = static_cast<double>(data.runs.size());
  double mean = 0.0;
  for (const auto& r : data.runs) mean += r.measured_kN_per_cm / n;
  double ss_tot = 0.0;
  for (const auto& r : data.runs) ss_tot += (r.measured_kN_per_cm - mean) * (r.measured_kN_per_cm - mean);
  auto compute = [&](const std::vector<double>& p, double& rmse, double& mae, double& bias, double& r2) {
    double ss = 0.0, abs_sum = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double e = data.runs[i].measured_kN_per_cm - p[i];
      ss += e * e;
      abs_sum += std::abs(e);
      sum += e;
    }
    rmse = std::sqrt(ss / n);
    mae = abs_sum / n;
    bias = sum / n;
    r2 = ss_tot > 0.0 ? 1.0 - ss / ss_tot : 0.0;
  };
  Metrics m;
  compute(predicted, m.rmse, m.mae, m.bias, m.r2);
  compute(cv_predicted, m.cv_rmse, m.cv_mae, m.cv_bias, m.cv_r2);
  const auto r = residuals_of(data, cv_predicted);
  m.cv_robust_rmse = std::sqrt(huber_ss(r, kScoreTau * robust_scale(r)) / n);
  return m;
}

LoopResult run_loop(const stats::MeasuredDataset& data, const Baseline& baseline, const LoopOptions& options) {
  if (data.runs.size() < 8) throw InputError({data.file, std::nullopt, "measured_kN_per_cm"}, "the loop needs at least 8 runs");
  LoopResult out;
  out.model = baseline.name();
  out.n_runs = data.runs.size();
  out.calibration_meaning = baseline.calibration_meaning();
  const auto folds = folds_for(data, options.k_folds, &out.cross_validation);
  const std::size_t n = data.runs.size();

  const StageFitter fixed(data, baseline, folds, false, options.exact_cv);
  out.before = fixed.fit({}, "before", nullptr);
  const bool calibrate = options.calibrate && !baseline.calibration().empty();
  const StageFitter fitter(data, baseline, folds, calibrate, options.exact_cv);
  Stage current = out.before;
  if (calibrate) {
    out.calibrated = fitter.fit({}, "calibrated", nullptr);
    current = *out.calibrated;
  }

  const auto library = effect_library(data, baseline);
  std::vector<const Effect*> remaining, chosen;
  for (const auto& e : library) {
    if (!options.effects.empty() &&
        std::find(options.effects.begin(), options.effects.end(), e->name()) == options.effects.end()) {
      out.rejected.push_back({e->name(), "not tried (not among the effects asked for)"});
    } else if (auto why = e->not_applicable()) {
      out.rejected.push_back({e->name(), "not applicable: " + *why});
    } else {
      remaining.push_back(e.get());
    }
  }

  while (!remaining.empty()) {
    std::vector<Candidate> cands, wide_cands;
    for (const auto* e : remaining) {
      auto set = chosen;
      set.push_back(e);
      cands.push_back({e, fitter.fit(set, "+ " + e->name(), &current)});
      const bool has_wide = std::any_of(e->parameters().begin(), e->parameters().end(),
                                        [](const ParameterSpec& s) { return s.has_wide_range(); });
      if (has_wide) wide_cands.push_back({e, fitter.fit(set, "+ " + e->name() + " (wide)", &current, true), true});
    }
    // A common clip for the round, so the robust scores compare.
    double sigma = robust_scale(residuals_of(data, current.cv_predicted));
    for (const auto& c : cands) sigma = std::min(sigma, robust_scale(residuals_of(data, c.stage.cv_predicted)));
    const double tau = kScoreTau * std::max(sigma, 1e-12);
    const double current_score = std::sqrt(huber_ss(residuals_of(data, current.cv_predicted), tau) / static_cast<double>(n));
    for (auto* list : {&cands, &wide_cands})
    for (auto& c : *list) {
      c.score = std::sqrt(huber_ss(residuals_of(data, c.stage.cv_predicted), tau) / static_cast<double>(n));
      const double tau_fit = kScoreTau * std::max(c.stage.scale, 1e-12);
      const double ss0 = huber_ss(residuals_of(data, current.predicted), tau_fit);
      const double ss1 = huber_ss(residuals_of(data, c.stage.predicted), tau_fit);
      const std::size_t k0 = current.n_parameters, k1 = c.stage.n_parameters;
      c.aicc_current = aicc(ss0, n, k0);
      c.aicc = aicc(ss1, n, k1);
      if (ss1 < ss0 && n > k1) {
        const double df1 = static_cast<double>(k1 - k0), df2 = static_cast<double>(n - k1);
        const double f = ((ss0 - ss1) / df1) / (std::max(ss1, 1e-300) / df2);
        c.p = std::isfinite(f) ? boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(df1, df2), f)) : 0.0;
      }
      c.wald_z = 0.0;
      for (const auto& [name, params] : c.stage.effects)
        if (name == c.effect->name())
          for (std::size_t j = 0; j < params.size(); ++j) {
            const double null = c.effect->parameters()[j].null_value;
            const double se = params[j].wald_standard_error;
            if (std::isfinite(null) && std::isfinite(se) && se > 0.0) c.wald_z = std::max(c.wald_z, std::abs(params[j].value - null) / se);
          }
      c.pays = c.p < options.max_p && c.aicc < c.aicc_current - options.min_aicc_drop &&
               c.score < current_score * (1.0 - options.min_cv_gain) && c.wald_z >= options.min_wald_z;
    }
    std::vector<Candidate*> paying;
    for (auto& c : cands)
      if (c.pays) paying.push_back(&c);
    // The best candidate fitted in the wide ranges that pays with a value outside what a soil or
    // an instrument can have: when the plausible candidates gain less than half of what it gains,
    // the structure is the vocabulary's gap, not that effect.
    const Candidate* implausible = nullptr;
    for (const auto& c : wide_cands) {
      if (!c.pays || outside_range(c).empty()) continue;
      if (!implausible || c.score < implausible->score) implausible = &c;
    }
    double best_plausible_score = current_score;
    for (const auto* c : paying) best_plausible_score = std::min(best_plausible_score, c->score);
    if (implausible && current_score - best_plausible_score < 0.5 * (current_score - implausible->score)) {
      UnexplainedStructure u;
      u.closest_effect = implausible->effect->name();
      u.needs = outside_range(*implausible);
      u.cv_robust_current = current_score;
      u.cv_robust_closest = implausible->score;
      u.cv_robust_best_plausible = best_plausible_score;
      for (const auto& [name, params] : implausible->stage.effects)
        if (name == u.closest_effect) u.parameters = params;
      u.reason = "residual structure not explained by the vocabulary: the best candidate, " + u.closest_effect +
                 ", would need " + u.needs + " (" + pay_summary(*implausible, current_score) +
                 "); within what a soil or an instrument can have, the best candidate lowers the error only to " +
                 report::significant(best_plausible_score, 4) + " kN/cm, so no effect is named";
      u.residuals = residual_table(data, residuals_of(data, current.predicted));
      out.rejected.push_back({u.closest_effect, "needs " + u.needs});
      out.unexplained = std::move(u);
      break;
    }
    if (paying.empty()) {
      for (const auto& c : cands) out.rejected.push_back({c.effect->name(), "does not pay: " + pay_summary(c, current_score)});
      break;
    }
    std::sort(paying.begin(), paying.end(), [](const Candidate* a, const Candidate* b) { return a->score < b->score; });
    Candidate* best = paying.front();
    std::vector<double> change_best(n);
    for (std::size_t i = 0; i < n; ++i) change_best[i] = best->stage.predicted[i] - current.predicted[i];
    std::vector<Candidate*> twins;
    std::map<const Candidate*, double> twin_r;
    for (auto* o : paying) {
      if (o == best) continue;
      std::vector<double> change(n);
      for (std::size_t i = 0; i < n; ++i) change[i] = o->stage.predicted[i] - current.predicted[i];
      const double r = correlation(change_best, change);
      if (r > options.confounding_r &&
          current_score - o->score >= options.confounded_gain_share * (current_score - best->score)) {
        twins.push_back(o);
        twin_r[o] = r;
      }
    }
    if (!twins.empty()) {
      std::vector<std::string> group = {best->effect->name()};
      for (auto* t : twins) group.push_back(t->effect->name());
      out.confounded.push_back(group);
      twins.insert(twins.begin(), best);
      for (auto* t : twins) {
        std::string others;
        for (const auto& g : group)
          if (g != t->effect->name()) others += (others.empty() ? "" : ", ") + g;
        const double r = t == best ? twin_r.begin()->second : twin_r[t];
        out.rejected.push_back({t->effect->name(),
                                "confounded with " + others +
                                    " in this design: their fitted changes to the prediction correlate (r = " +
                                    report::fixed(r, 3) + ") over the runs and both lower the error alike (" + pay_summary(*t, current_score) +
                                    "); the data cannot tell them apart, so neither is claimed"});
        remaining.erase(std::find(remaining.begin(), remaining.end(), t->effect));
      }
      continue;
    }
    AddedEffect added;
    added.name = best->effect->name();
    added.notes = best->effect->notes();
    added.meaning = best->effect->meaning();
    added.signature = best->effect->signature();
    added.extension = best->effect->extension();
    added.cv_rmse_before = current.metrics.cv_rmse;
    added.cv_rmse_after = best->stage.metrics.cv_rmse;
    added.cv_robust_before = current_score;
    added.cv_robust_after = best->score;
    added.p = best->p;
    added.aicc_before = best->aicc_current;
    added.aicc_after = best->aicc;
    added.after = best->stage.metrics;
    out.effects.push_back(added);
    chosen.push_back(best->effect);
    current = best->stage;
    out.steps.push_back(current);
    remaining.erase(std::find(remaining.begin(), remaining.end(), best->effect));
  }
  out.after = current;
  out.after.label = "after";
  // The parameters as the final joint fit has them.
  for (auto& e : out.effects)
    for (const auto& [name, params] : out.after.effects)
      if (name == e.name) e.parameters = params;
  const auto r = residuals_of(data, out.after.predicted);
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(r[i]) > 3.5 * out.after.scale && out.after.scale > 0.0) out.outliers.push_back(i);
  out.structure.emplace_back("before", residual_structure(data, residuals_of(data, out.before.predicted)));
  if (out.calibrated)
    out.structure.emplace_back("calibrated", residual_structure(data, residuals_of(data, out.calibrated->predicted)));
  out.structure.emplace_back("after", residual_structure(data, r));
  return out;
}

}  // namespace draftlab::loop

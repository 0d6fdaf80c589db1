#include "draftlab/compare/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "draftlab/report/number.hpp"
#include "draftlab/stats/replicate_noise.hpp"

namespace draftlab::compare {

namespace {

using report::fixed;

std::string fixed(const std::optional<double>& v, int decimals) { return v ? fixed(*v, decimals) : ""; }

// p-values as SPSS prints them, but "< .001" rather than ".000" for the smallest.
std::string p_text(const std::optional<double>& p) {
  if (!p) return "";
  if (*p < 0.0005) return "< 0.001";
  return fixed(*p, 3);
}

// Small probabilities keep their size: 6.24e-05, not "< 0.001".
std::string scientific(double p) { return report::significant(p, 3); }

std::string num(double v) { return report::significant(v); }

std::vector<Trend> trends(const std::vector<TreatmentSummary>& cells,
                          const std::function<double(const Treatment&)>& panel,
                          const std::function<double(const Treatment&)>& group,
                          const std::function<double(const Treatment&)>& x, int max_degree) {
  std::map<std::pair<double, double>, std::vector<const TreatmentSummary*>> by;
  for (const auto& c : cells) by[{panel(c.treatment), group(c.treatment)}].push_back(&c);
  std::vector<Trend> out;
  for (const auto& [levels, members] : by) {
    std::vector<double> xs, measured, predicted;
    std::set<double> distinct;
    for (const auto* c : members) {
      xs.push_back(x(c->treatment));
      distinct.insert(xs.back());
      measured.push_back(c->measured_mean_kN_per_cm);
      predicted.push_back(c->predicted_kN_per_cm);
    }
    const int degree = std::min(max_degree, static_cast<int>(distinct.size()) - 1);
    for (bool is_measured : {true, false}) {
      Trend t{levels.first, levels.second, is_measured, std::nullopt, ""};
      if (degree < 1) {
        t.problem = "one level only: no line";
      } else {
        try {
          t.fit = stats::polynomial_fit(xs, is_measured ? measured : predicted, degree);
        } catch (const InputError& e) {
          t.problem = e.what();
        }
      }
      out.push_back(std::move(t));
    }
  }
  return out;
}

}  // namespace

stats::Dataset dataset_of(const Comparison& c) {
  std::vector<double> block, speed, rake, depth, measured, predicted;
  std::vector<long> lines;
  for (const auto& p : c.pairs) {
    const auto& t = p.run.treatment;
    block.push_back(t.block);
    speed.push_back(t.speed_kph);
    rake.push_back(t.rake_deg);
    depth.push_back(t.depth_cm);
    measured.push_back(p.run.measured_kN_per_cm);
    predicted.push_back(p.prediction.predicted_kN_per_cm);
    lines.push_back(p.run.line);
  }
  stats::Dataset d;
  d.add_factor_from_numbers("block", block, "block");
  d.add_factor_from_numbers("speed", speed, "speed_kph");
  d.add_factor_from_numbers("rake", rake, "rake_deg");
  d.add_factor_from_numbers("depth", depth, "depth_cm");
  d.add_variable(stats::kMeasuredColumn, measured);
  d.add_variable(stats::kPredictedColumn, predicted);
  d.source_file = c.measured_file;
  d.source_lines = lines;
  return d;
}

Analysis analyse(const Comparison& comparison) {
  const auto data = dataset_of(comparison);
  std::vector<std::string> varying;
  for (const auto& f : stats::design_factors())
    if (data.factor(f).levels.size() > 1) varying.push_back(f);
  Analysis a;
  if (varying.empty()) {
    a.not_available = "no design factor has more than one level";
    return a;
  }
  try {
    a.result = stats::analyse_measured(data, stats::main_effects_and_two_way(varying));
  } catch (const InputError& e) {
    a.not_available = e.what();
  }
  return a;
}

report::Table replicate_table(const Comparison& comparison) {
  std::vector<double> measured, predicted;
  std::vector<std::string> treatment;
  for (const auto& p : comparison.pairs) {
    measured.push_back(p.run.measured_kN_per_cm);
    predicted.push_back(p.prediction.predicted_kN_per_cm);
    treatment.push_back(stats::replicate_key(p.run.treatment));
  }
  const stats::ReplicateReport r = stats::replicate_report(measured, predicted, treatment);
  report::Table t;
  t.id = "replicates";
  t.caption = "Replicate scatter and the prediction's miss (kN/cm; the blocks of a treatment as replicates)";
  t.header = {"Runs", "Treatments", "Within-treatment SD", "Floor RMSE", "Lack-of-fit RMS", "RMSE",
              "F (lack of fit)", "df", "P(F >= f)", "P(F <= f)"};
  t.numeric.assign(t.header.size(), true);
  if (!r.floor) {
    t.note = "Not available: " + r.why + ".";
    return t;
  }
  const stats::ReplicateFloor& f = *r.floor;
  std::vector<std::string> row = {std::to_string(f.runs), std::to_string(f.treatments), fixed(f.within_sd, 4),
                                  fixed(f.floor_rmse, 4)};
  if (r.split) {
    const stats::ReplicateNoise& n = *r.split;
    row.insert(row.end(), {fixed(n.lack_rms, 4), fixed(n.rmse, 4), fixed(n.f, 4),
                           std::to_string(f.treatments) + ", " + std::to_string(f.df_within),
                           scientific(n.p_farther), scientific(n.p_closer)});
    t.note =
        "Floor RMSE: the runs about their own treatment means, which no prediction made once per treatment "
        "gets under; RMSE^2 = floor^2 + lack^2. F = [sum n_t (mean_t - predicted_t)^2 / T] / s^2 on (T, N - T) "
        "df, normal errors: a small P(F >= f) is a miss larger than the scatter explains; a small P(F <= f) a "
        "prediction nearer the measured means than even the true means would be (one fitted to, or taken "
        "from, these measurements).";
  } else {
    row.resize(t.header.size());
    t.note = "Only the floor: " + r.why + ".";
  }
  t.rows.push_back(row);
  return t;
}

std::vector<report::Table> analysis_tables(const stats::MeasuredAnalysis& a) {
  std::vector<report::Table> out;
  {
    report::Table t;
    t.id = "ks";
    t.caption = "One-sample Kolmogorov-Smirnov test against a normal distribution (thesis Tables 5.3, 5.11)";
    t.header = {"Variable",   "Group",      "N",          "Mean",  "Std. deviation",
                "D absolute", "D positive", "D negative", "K-S Z", "Asymp. sig. (2-tailed)"};
    t.numeric = {false, false, true, true, true, true, true, true, true, true};
    for (const auto& g : a.normality)
      t.rows.push_back({g.variable, g.group, std::to_string(g.ks.n), fixed(g.ks.mean, 4), fixed(g.ks.sd, 5),
                        fixed(g.ks.d_absolute, 3), fixed(g.ks.d_positive, 3), fixed(g.ks.d_negative, 3),
                        fixed(g.ks.z, 3), fixed(g.ks.p, 3)});
    t.note =
        "Mean and SD estimated from the sample; asymptotic p from the Kolmogorov distribution, no Lilliefors "
        "correction (as SPSS NPAR TESTS).";
    out.push_back(std::move(t));
  }
  for (const auto& [variable, g] : a.anova) {
    report::Table t;
    t.id = "anova-" + variable;
    t.caption = "Tests of between-subjects effects (Type III), dependent variable " + variable +
                " (thesis Tables 5.4, 5.12)";
    t.header = {"Source", "Type III sum of squares", "df", "Mean square", "F", "Sig."};
    t.numeric = {false, true, true, true, true, true};
    // A deterministic model predicts one value per treatment: the error sum of squares is zero
    // but for rounding, F = MS / ~0 runs to 1e31 and every term looks "significant". There is
    // nothing to test: say so instead of printing F.
    const bool exact = g.error.ss <= 1e-12 * std::max(g.corrected_total.ss, 1e-300);
    auto row = [&](const stats::AnovaRow& r) {
      t.rows.push_back({r.source, fixed(r.ss, 3), std::to_string(r.df), fixed(r.ms, 3),
                        exact ? std::string("-") : fixed(r.f, 3), exact ? std::string("-") : p_text(r.p)});
    };
    row(g.corrected_model);
    row(g.intercept);
    for (const auto& r : g.terms) row(r);
    row(g.error);
    row(g.total);
    row(g.corrected_total);
    t.note = "R squared = " + fixed(g.r2, 3) + " (adjusted " + fixed(g.r2_adj, 3) +
             "); uncorrected (model / total, " + "the form of thesis Table 5.4) " +
             fixed(g.r2_uncorrected, 3) + " (adjusted " + fixed(g.r2_adj_uncorrected, 3) +
             "). N = " + std::to_string(g.n) + ".";
    if (exact)
      t.note = "An exact fit: " + variable +
               " has no residual variance (one value per treatment, as a deterministic model gives), so no F "
               "test is made and no term is called significant. " + t.note;
    out.push_back(std::move(t));
  }
  if (a.paired) {
    const auto& p = *a.paired;
    report::Table t;
    t.id = "paired-t";
    t.caption = "Paired samples t-test, measured - predicted (thesis Table 5.13)";
    t.header = {"N", "Mean", "Std. deviation", "Std. error mean", "CI lower", "CI upper",
                "t", "df",   "Sig. (2-tailed)"};
    t.numeric.assign(t.header.size(), true);
    t.rows.push_back({std::to_string(p.n), fixed(p.mean, 4), fixed(p.sd, 4), fixed(p.se, 5),
                      fixed(p.ci_lower, 4), fixed(p.ci_upper, 4), fixed(p.t, 3), std::to_string(p.df),
                      fixed(p.p, 3)});
    t.note = fixed(100.0 * p.confidence, 0) + " % confidence interval of the mean difference.";
    out.push_back(std::move(t));
  }
  if (a.regression) {
    const auto& r = *a.regression;
    report::Table t;
    t.id = "regression";
    t.caption = "Linear regression of measured on predicted specific draft (thesis Sec. 5.5, Figure 5.3)";
    t.header = {"Term", "Coefficient", "Std. error", "t", "Sig."};
    t.numeric = {false, true, true, true, true};
    t.rows.push_back({"Intercept", fixed(r.intercept, 4), fixed(r.se_intercept, 4), fixed(r.t_intercept, 3),
                      p_text(r.p_intercept)});
    t.rows.push_back({"Slope (predicted)", fixed(r.slope, 4), fixed(r.se_slope, 4), fixed(r.t_slope, 3),
                      p_text(r.p_slope)});
    t.note = "N = " + std::to_string(r.n) + ", R = " + fixed(r.r, 3) + ", R squared = " + fixed(r.r2, 3) +
             " (adjusted " + fixed(r.r2_adj, 3) + "), residual standard error " + fixed(r.sigma, 4) +
             " kN/cm, F = " + fixed(r.f, 1) + " on 1 and " + std::to_string(r.df_residual) + " df.";
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<Trend> rake_trends(const std::vector<TreatmentSummary>& cells) {
  return trends(
      cells, [](const Treatment& t) { return t.speed_kph; }, [](const Treatment& t) { return t.depth_cm; },
      [](const Treatment& t) { return t.rake_deg; }, 3);
}

std::vector<Trend> depth_trends(const std::vector<TreatmentSummary>& cells) {
  return trends(
      cells, [](const Treatment& t) { return t.rake_deg; }, [](const Treatment& t) { return t.speed_kph; },
      [](const Treatment& t) { return t.depth_cm; }, 1);
}

std::string equation(const stats::PolynomialFit& fit) {
  std::string s = "y =";
  for (int k = fit.degree; k >= 0; --k) {
    const double a = fit.coefficients[static_cast<std::size_t>(k)];
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.4g", std::abs(a));
    s += k == fit.degree ? (a < 0 ? " -" : " ") : (a < 0 ? " - " : " + ");
    s += buf;
    if (k >= 2)
      s += " x^" + std::to_string(k);
    else if (k == 1)
      s += " x";
  }
  return s;
}

report::Table trend_table(const std::vector<Trend>& trends, const std::string& caption,
                          const std::string& panel_name, const std::string& group_name) {
  report::Table t;
  t.caption = caption;
  t.header = {panel_name, group_name, "Data", "Equation of best fit", "R squared", "Points"};
  t.numeric = {true, true, false, false, true, true};
  for (const auto& tr : trends) {
    const std::string data = tr.measured ? "measured means" : "predicted";
    if (tr.fit)
      t.rows.push_back({num(tr.panel), num(tr.group), data, equation(*tr.fit), fixed(tr.fit->r2, 3),
                        std::to_string(tr.fit->n)});
    else
      t.rows.push_back({num(tr.panel), num(tr.group), data, "not fitted: " + tr.problem, "", ""});
  }
  return t;
}

}  // namespace draftlab::compare

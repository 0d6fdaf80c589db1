#include <algorithm>
#include <cmath>
#include <cstdio>

#include "draftlab/stats/measured.hpp"

namespace draftlab::stats {

namespace {

// A number as SPSS prints it: fixed decimals, no leading zero before the point (.997, -.125).
std::string spss(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.rfind("0.", 0) == 0) s.erase(0, 1);
  if (s.rfind("-0.", 0) == 0) s.erase(1, 1);
  if (s == "-.000" || (s.find_first_not_of("-.0") == std::string::npos && s[0] == '-')) s.erase(0, 1);
  return s;
}

std::string spss(std::optional<double> v, int decimals) { return v ? spss(*v, decimals) : ""; }

std::string pad_left(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

std::string pad_right(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string line(const std::string& label, const std::vector<std::string>& cells, std::size_t label_width,
                 std::size_t cell_width) {
  std::string s = pad_right(label, label_width);
  for (const auto& c : cells) s += pad_left(c, cell_width);
  return s + "\n";
}

}  // namespace

std::string ks_table_text(const std::vector<GroupKs>& rows) {
  std::string out;
  std::size_t i = 0;
  while (i < rows.size()) {
    // One table per variable, one column per group, as SPSS lays it out.
    std::size_t j = i;
    while (j < rows.size() && rows[j].variable == rows[i].variable) ++j;
    std::vector<std::string> head, n, mean, sd, da, dp, dn, z, p;
    for (std::size_t k = i; k < j; ++k) {
      const auto& r = rows[k].ks;
      head.push_back(rows[k].group);
      n.push_back(std::to_string(r.n));
      mean.push_back(spss(r.mean, 4));
      sd.push_back(spss(r.sd, 5));
      da.push_back(spss(r.d_absolute, 3));
      dp.push_back(spss(r.d_positive, 3));
      dn.push_back(spss(r.d_negative, 3));
      z.push_back(spss(r.z, 3));
      p.push_back(spss(r.p, 3));
    }
    out += "One-Sample Kolmogorov-Smirnov Test: " + rows[i].variable + "\n";
    const std::size_t L = 36, W = 10;
    out += line("", head, L, W);
    out += line("N", n, L, W);
    out += line("Normal Parameters      Mean", mean, L, W);
    out += line("                       Std. Deviation", sd, L, W);
    out += line("Most Extreme           Absolute", da, L, W);
    out += line("Differences            Positive", dp, L, W);
    out += line("                       Negative", dn, L, W);
    out += line("Kolmogorov-Smirnov Z", z, L, W);
    out += line("Asymp. Sig. (2-tailed)", p, L, W);
    out += "Test distribution: normal, mean and sd from the data (no Lilliefors correction).\n\n";
    i = j;
  }
  return out;
}

std::string anova_table_text(const GlmResult& g) {
  std::string out = "Tests of Between-Subjects Effects\nDependent Variable: " + g.response + "\n";
  const std::size_t L = 20, W = 14;
  out += line("Source", {"Type III SS", "df", "Mean Square", "F", "Sig."}, L, W);
  auto row = [&](const AnovaRow& r, const std::string& label) {
    out += line(label, {spss(r.ss, 3), std::to_string(r.df), spss(r.ms, 3), spss(r.f, 3), spss(r.p, 3)}, L, W);
  };
  row(g.corrected_model, "Corrected Model");
  row(g.model, "Model (uncorrected)");
  row(g.intercept, "Intercept");
  for (const auto& t : g.terms) {
    std::string label = t.source;
    for (auto& c : label)
      if (c == ':') c = '*';
    row(t, label);
  }
  row(g.error, "Error");
  row(g.total, "Total");
  row(g.corrected_total, "Corrected Total");
  out += "R Squared = " + spss(g.r2, 3) + " (Adjusted R Squared = " + spss(g.r2_adj, 3) + ")\n";
  out += "Uncorrected (Model / Total, as thesis Table 5.4 prints it): R Squared = " + spss(g.r2_uncorrected, 3) +
         " (Adjusted R Squared = " + spss(g.r2_adj_uncorrected, 3) + ")\n\n";
  return out;
}

std::string paired_t_text(const PairedT& t, const std::string& a_name, const std::string& b_name) {
  std::string out = "Paired Samples Test: " + a_name + " - " + b_name + "\n";
  const std::size_t L = 0, W = 13;
  const std::string ci = std::to_string(static_cast<int>(std::lround(t.confidence * 100))) + "% CI ";
  out += line("", {"N", "Mean", "Std. Dev.", "Std. Error", ci + "Lower", ci + "Upper", "t", "df", "Sig. (2-t)"}, L, W);
  // The mean to 5 decimals: 0.00625 is a double just below the half-way point, which %.4f
  // would print .0062 where SPSS printed .0063.
  out += line("", {std::to_string(t.n), spss(t.mean, 5), spss(t.sd, 4), spss(t.se, 5), spss(t.ci_lower, 5),
                   spss(t.ci_upper, 5), spss(t.t, 3), std::to_string(t.df), spss(t.p, 3)},
              L, W);
  return out + "\n";
}

std::string regression_text(const LinearRegression& r, const std::string& y_name, const std::string& x_name) {
  std::string out = "Linear Regression: " + y_name + " on " + x_name + "\n";
  const std::size_t L = std::max<std::size_t>(14, x_name.size() + 2), W = 14;
  out += line("Model Summary", {"R", "R Square", "Adj. R Square", "Std. Error"}, L, W);
  out += line("", {spss(r.r, 3), spss(r.r2, 3), spss(r.r2_adj, 3), spss(r.sigma, 5)}, L, W);
  out += line("ANOVA", {"F", "df1", "df2", "Sig."}, L, W);
  out += line("", {spss(r.f, 3), "1", std::to_string(r.df_residual), spss(r.p, 3)}, L, W);
  out += line("Coefficients", {"B", "Std. Error", "t", "Sig."}, L, W);
  out += line("(Constant)", {spss(r.intercept, 5), spss(r.se_intercept, 5), spss(r.t_intercept, 3), spss(r.p_intercept, 3)},
              L, W);
  out += line(x_name, {spss(r.slope, 5), spss(r.se_slope, 5), spss(r.t_slope, 3), spss(r.p_slope, 3)}, L, W);
  return out + "\n";
}

std::string polynomial_text(const PolynomialFit& f) {
  std::string out = "y =";
  for (int k = f.degree; k >= 0; --k) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s %.4g", k == f.degree ? (f.coefficients[static_cast<std::size_t>(k)] < 0 ? "-" : "")
                                                               : (f.coefficients[static_cast<std::size_t>(k)] < 0 ? "-" : "+"),
                  std::abs(f.coefficients[static_cast<std::size_t>(k)]));
    out += buf;
    if (k >= 2)
      out += "x^" + std::to_string(k);
    else if (k == 1)
      out += "x";
  }
  return out + "   (R^2 = " + spss(f.r2, 4) + ", n = " + std::to_string(f.n) + ")\n";
}

std::string to_text(const MeasuredAnalysis& a) {
  std::string out = "N = " + std::to_string(a.n) + " runs\n\n";
  out += ks_table_text(a.normality);
  for (const auto& [variable, glm] : a.anova) out += anova_table_text(glm);
  if (a.paired)
    out += paired_t_text(*a.paired, kMeasuredColumn, kPredictedColumn);
  else
    out += "Paired t-test: not available (" + a.not_available + ")\n\n";
  if (a.regression)
    out += regression_text(*a.regression, kMeasuredColumn, kPredictedColumn);
  else
    out += "Regression of measured on predicted: not available (" + a.not_available + ")\n";
  return out;
}

}  // namespace draftlab::stats

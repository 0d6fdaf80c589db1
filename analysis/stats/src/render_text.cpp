#include <algorithm>
#include <cmath>
#include <cstdio>

#include "draftlab/stats/measured.hpp"
#include "draftlab/stats/tables.hpp"

namespace draftlab::stats {

namespace {

std::string spss(std::optional<double> v, int decimals) { return v ? spss_number(*v, decimals) : ""; }

std::string ss_label(const std::string& term) {
  std::string label = term;
  std::replace(label.begin(), label.end(), ':', '*');  // SPSS writes interactions a*b
  return label;
}

}  // namespace

std::string spss_number(double v, int decimals) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.rfind("0.", 0) == 0) s.erase(0, 1);
  if (s.rfind("-0.", 0) == 0) s.erase(1, 1);
  if (s[0] == '-' && s.find_first_not_of("-.0") == std::string::npos) s.erase(0, 1);  // -.000 -> .000
  return s;
}

std::vector<Table> ks_tables(const std::vector<GroupKs>& rows) {
  std::vector<Table> out;
  for (std::size_t i = 0; i < rows.size();) {
    std::size_t j = i;
    while (j < rows.size() && rows[j].variable == rows[i].variable) ++j;
    Table t;
    t.title = "One-Sample Kolmogorov-Smirnov Test: " + rows[i].variable;
    t.columns.push_back("");
    const char* labels[] = {"N",
                            "Normal Parameters: Mean",
                            "Normal Parameters: Std. Deviation",
                            "Most Extreme Differences: Absolute",
                            "Most Extreme Differences: Positive",
                            "Most Extreme Differences: Negative",
                            "Kolmogorov-Smirnov Z",
                            "Asymp. Sig. (2-tailed)"};
    for (const char* l : labels) t.rows.push_back({l});
    for (std::size_t k = i; k < j; ++k) {
      const auto& r = rows[k].ks;
      t.columns.push_back(rows[k].group);
      const std::string cells[] = {std::to_string(r.n),          spss_number(r.mean, 4),
                                   spss_number(r.sd, 5),         spss_number(r.d_absolute, 3),
                                   spss_number(r.d_positive, 3), spss_number(r.d_negative, 3),
                                   spss_number(r.z, 3),          spss_number(r.p, 3)};
      for (std::size_t c = 0; c < std::size(cells); ++c) t.rows[c].push_back(cells[c]);
    }
    t.notes.push_back("Test distribution: normal, mean and sd from the data (no Lilliefors correction).");
    out.push_back(std::move(t));
    i = j;
  }
  return out;
}

Table anova_table(const GlmResult& g) {
  Table t;
  t.title = "Tests of Between-Subjects Effects. Dependent Variable: " + g.response;
  t.columns = {"Source", "Type III Sum of Squares", "df", "Mean Square", "F", "Sig."};
  auto row = [&](const AnovaRow& r, const std::string& label) {
    t.rows.push_back(
        {label, spss_number(r.ss, 3), std::to_string(r.df), spss(r.ms, 3), spss(r.f, 3), spss(r.p, 3)});
  };
  row(g.corrected_model, "Corrected Model");
  row(g.model, "Model (uncorrected)");
  row(g.intercept, "Intercept");
  for (const auto& term : g.terms) row(term, ss_label(term.source));
  row(g.error, "Error");
  row(g.total, "Total");
  row(g.corrected_total, "Corrected Total");
  t.notes.push_back("R Squared = " + spss_number(g.r2, 3) +
                    " (Adjusted R Squared = " + spss_number(g.r2_adj, 3) + ")");
  t.notes.push_back("Uncorrected (Model / Total, as thesis Table 5.4 prints it): R Squared = " +
                    spss_number(g.r2_uncorrected, 3) +
                    " (Adjusted R Squared = " + spss_number(g.r2_adj_uncorrected, 3) + ")");
  return t;
}

Table paired_t_table(const PairedT& p, const std::string& a_name, const std::string& b_name) {
  Table t;
  t.title = "Paired Samples Test: " + a_name + " - " + b_name;
  const std::string ci = std::to_string(static_cast<int>(std::lround(p.confidence * 100))) + "% CI ";
  t.columns = {"",           "N", "Mean", "Std. Deviation", "Std. Error Mean", ci + "Lower",
               ci + "Upper", "t", "df",   "Sig. (2-tailed)"};
  // The mean to 5 decimals: the thesis's 0.00625 is a double just below the half-way point,
  // which 4 decimals would print .0062 where SPSS printed .0063.
  t.rows.push_back({"Pair 1", std::to_string(p.n), spss_number(p.mean, 5), spss_number(p.sd, 4),
                    spss_number(p.se, 5), spss_number(p.ci_lower, 5), spss_number(p.ci_upper, 5),
                    spss_number(p.t, 3), std::to_string(p.df), spss_number(p.p, 3)});
  return t;
}

std::vector<Table> regression_tables(const LinearRegression& r, const std::string& y_name,
                                     const std::string& x_name) {
  const std::string of = ": " + y_name + " on " + x_name;
  Table summary{
      "Model Summary" + of,
      {"Model", "R", "R Square", "Adjusted R Square", "Std. Error of the Estimate"},
      {{"1", spss_number(r.r, 3), spss_number(r.r2, 3), spss_number(r.r2_adj, 3), spss_number(r.sigma, 5)}},
      {}};
  const double ss_reg = r.ss_regression, ss_res = r.ss_residual;
  Table anova{"ANOVA" + of,
              {"Model", "Sum of Squares", "df", "Mean Square", "F", "Sig."},
              {{"Regression", spss_number(ss_reg, 3), "1", spss_number(ss_reg, 3), spss_number(r.f, 3),
                spss_number(r.p, 3)},
               {"Residual", spss_number(ss_res, 3), std::to_string(r.df_residual),
                spss_number(r.sigma * r.sigma, 5), "", ""},
               {"Total", spss_number(ss_reg + ss_res, 3), std::to_string(r.df_residual + 1), "", "", ""}},
              {}};
  Table coefficients{"Coefficients" + of,
                     {"Model", "B", "Std. Error", "t", "Sig."},
                     {{"(Constant)", spss_number(r.intercept, 5), spss_number(r.se_intercept, 5),
                       spss_number(r.t_intercept, 3), spss_number(r.p_intercept, 3)},
                      {x_name, spss_number(r.slope, 5), spss_number(r.se_slope, 5), spss_number(r.t_slope, 3),
                       spss_number(r.p_slope, 3)}},
                     {}};
  return {summary, anova, coefficients};
}

std::string render_text(const Table& t) {
  std::vector<std::size_t> width(t.columns.size(), 0);
  for (std::size_t c = 0; c < t.columns.size(); ++c) width[c] = t.columns[c].size();
  for (const auto& row : t.rows)
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c)
      width[c] = std::max(width[c], row[c].size());
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string& v = c < cells.size() ? cells[c] : std::string();
      const std::string pad(width[c] - v.size(), ' ');
      s += c == 0 ? v + pad : "  " + pad + v;
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s + "\n";
  };
  std::string out = t.title + "\n" + line(t.columns);
  for (const auto& row : t.rows) out += line(row);
  for (const auto& n : t.notes) out += n + "\n";
  return out + "\n";
}

std::string ks_table_text(const std::vector<GroupKs>& rows) {
  std::string out;
  for (const auto& t : ks_tables(rows)) out += render_text(t);
  return out;
}

std::string anova_table_text(const GlmResult& glm) { return render_text(anova_table(glm)); }

std::string paired_t_text(const PairedT& t, const std::string& a_name, const std::string& b_name) {
  return render_text(paired_t_table(t, a_name, b_name));
}

std::string regression_text(const LinearRegression& fit, const std::string& y_name,
                            const std::string& x_name) {
  std::string out;
  for (const auto& t : regression_tables(fit, y_name, x_name)) out += render_text(t);
  return out;
}

std::string polynomial_text(const PolynomialFit& f) {
  std::string out = "y =";
  for (int k = f.degree; k >= 0; --k) {
    const double a = f.coefficients[static_cast<std::size_t>(k)];
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s %.4g", a < 0 ? "-" : (k == f.degree ? "" : "+"), std::abs(a));
    out += buf;
    if (k >= 2)
      out += "x^" + std::to_string(k);
    else if (k == 1)
      out += "x";
  }
  return out + "   (R^2 = " + spss_number(f.r2, 4) + ", n = " + std::to_string(f.n) + ")\n";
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

#include "draftlab/stats/measured.hpp"
#include "draftlab/core/json.hpp"

namespace draftlab::stats {

namespace {

void write_ks(JsonWriter& w, const GroupKs& g) {
  w.begin_object()
      .field("variable", g.variable)
      .field("group", g.group)
      .field("n", g.ks.n)
      .field("mean", g.ks.mean)
      .field("sd", g.ks.sd)
      .field("d_absolute", g.ks.d_absolute)
      .field("d_positive", g.ks.d_positive)
      .field("d_negative", g.ks.d_negative)
      .field("z", g.ks.z)
      .field("p", g.ks.p)
      .end_object();
}

void write_row_body(JsonWriter& w, const AnovaRow& r) {
  w.field("ss", r.ss).field("df", r.df).field("ms", r.ms).field("f", r.f).field("p", r.p);
}

void write_row(JsonWriter& w, const std::string& key, const AnovaRow& r) {
  w.key(key).begin_object();
  write_row_body(w, r);
  w.end_object();
}

void write_glm(JsonWriter& w, const GlmResult& g) {
  w.begin_object();
  w.field("response", g.response).field("n", g.n);
  w.key("terms").begin_array();
  for (const auto& t : g.terms) {
    w.begin_object().field("term", t.source);
    write_row_body(w, t);
    w.end_object();
  }
  w.end_array();
  write_row(w, "intercept", g.intercept);
  write_row(w, "corrected_model", g.corrected_model);
  write_row(w, "model", g.model);
  write_row(w, "error", g.error);
  write_row(w, "total", g.total);
  write_row(w, "corrected_total", g.corrected_total);
  w.field("r2", g.r2)
      .field("r2_adj", g.r2_adj)
      .field("r2_uncorrected", g.r2_uncorrected)
      .field("r2_adj_uncorrected", g.r2_adj_uncorrected);
  w.end_object();
}

void write_paired(JsonWriter& w, const PairedT& t) {
  w.begin_object()
      .field("n", t.n)
      .field("mean", t.mean)
      .field("sd", t.sd)
      .field("se", t.se)
      .field("ci_lower", t.ci_lower)
      .field("ci_upper", t.ci_upper)
      .field("confidence", t.confidence)
      .field("t", t.t)
      .field("df", t.df)
      .field("p", t.p)
      .end_object();
}

void write_regression(JsonWriter& w, const LinearRegression& r) {
  w.begin_object()
      .field("n", r.n)
      .field("intercept", r.intercept)
      .field("slope", r.slope)
      .field("se_intercept", r.se_intercept)
      .field("se_slope", r.se_slope)
      .field("t_intercept", r.t_intercept)
      .field("p_intercept", r.p_intercept)
      .field("t_slope", r.t_slope)
      .field("p_slope", r.p_slope)
      .field("r", r.r)
      .field("r2", r.r2)
      .field("r2_adj", r.r2_adj)
      .field("sigma", r.sigma)
      .field("ss_regression", r.ss_regression)
      .field("ss_residual", r.ss_residual)
      .field("f", r.f)
      .field("df1", 1)
      .field("df2", r.df_residual)
      .field("p", r.p)
      .end_object();
}

void write_polynomial(JsonWriter& w, const PolynomialFit& f) {
  w.begin_object().field("degree", f.degree).field("n", f.n);
  w.key("coefficients").begin_array();
  for (double c : f.coefficients) w.number(c);
  w.end_array();
  w.field("ss_residual", f.ss_residual).field("r2", f.r2).field("r2_adj", f.r2_adj).field("sigma", f.sigma);
  w.end_object();
}

template <class T, class Write>
std::string one(const T& v, Write write) {
  JsonWriter w;
  write(w, v);
  return w.str();
}

}  // namespace

std::string ks_json(const GroupKs& row) { return one(row, write_ks); }
std::string glm_json(const GlmResult& glm) { return one(glm, write_glm); }
std::string paired_t_json(const PairedT& t) { return one(t, write_paired); }
std::string regression_json(const LinearRegression& fit) { return one(fit, write_regression); }
std::string polynomial_json(const PolynomialFit& fit) { return one(fit, write_polynomial); }

std::string to_json(const MeasuredAnalysis& a) {
  JsonWriter w;
  w.begin_object().field("n", a.n);
  w.key("normality").begin_array();
  for (const auto& g : a.normality) write_ks(w, g);
  w.end_array();
  w.key("anova").begin_object();
  for (const auto& [variable, glm] : a.anova) {
    w.key(variable);
    write_glm(w, glm);
  }
  w.end_object();
  w.key("paired_t");
  if (a.paired)
    write_paired(w, *a.paired);
  else
    w.null();
  w.key("regression");
  if (a.regression)
    write_regression(w, *a.regression);
  else
    w.null();
  if (!a.not_available.empty()) w.field("not_available", a.not_available);
  w.end_object();
  return w.str() + "\n";
}

}  // namespace draftlab::stats

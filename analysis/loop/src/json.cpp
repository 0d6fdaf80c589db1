#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>

#include "draftlab/loop/loop.hpp"

namespace draftlab::loop {

namespace {

QJsonValue number(double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(QJsonValue::Null); }
QString q(const std::string& s) { return QString::fromStdString(s); }

QJsonObject metrics_json(const Metrics& m) {
  QJsonObject o;
  o["rmse"] = number(m.rmse);
  o["mae"] = number(m.mae);
  o["bias"] = number(m.bias);
  o["r2"] = number(m.r2);
  o["cv_rmse"] = number(m.cv_rmse);
  o["cv_mae"] = number(m.cv_mae);
  o["cv_bias"] = number(m.cv_bias);
  o["cv_r2"] = number(m.cv_r2);
  o["cv_robust_rmse"] = number(m.cv_robust_rmse);
  return o;
}

void add_parameters(QJsonObject& o, const std::vector<FittedParameter>& params) {
  QJsonObject values, se, units, bounds;
  for (const auto& p : params) {
    values[q(p.name)] = number(p.value);
    se[q(p.name)] = number(p.standard_error);
    if (!p.unit.empty()) units[q(p.name)] = q(p.unit);
    if (p.at_bound) bounds[q(p.name)] = true;
  }
  o["parameters"] = values;
  o["standard_errors"] = se;
  o["units"] = units;
  if (!bounds.isEmpty()) o["at_bound"] = bounds;
}

QJsonObject stage_json(const Stage& s) {
  QJsonObject o = metrics_json(s.metrics);
  o["n_parameters"] = static_cast<int>(s.n_parameters);
  o["residual_scale_robust"] = number(s.scale);
  return o;
}

QJsonObject anova_row(const stats::AnovaRow& r) {
  QJsonObject o;
  o["source"] = q(r.source);
  o["ss"] = number(r.ss);
  o["df"] = r.df;
  o["ms"] = r.ms ? number(*r.ms) : QJsonValue();
  o["f"] = r.f ? number(*r.f) : QJsonValue();
  o["p"] = r.p ? number(*r.p) : QJsonValue();
  return o;
}

QJsonObject structure_json(const ResidualStructure& s) {
  QJsonObject o;
  if (s.anova) {
    QJsonObject a;
    a["terms_fitted"] = q(s.anova_terms);
    QJsonArray rows;
    for (const auto& r : s.anova->terms) rows.append(anova_row(r));
    rows.append(anova_row(s.anova->error));
    a["table"] = rows;
    a["r2"] = number(s.anova->r2);
    o["anova"] = a;
  } else {
    o["anova"] = QJsonValue();
    o["anova_unavailable"] = q(s.anova_unavailable);
  }
  QJsonArray regs;
  for (const auto& c : s.regressions) {
    QJsonObject r;
    r["column"] = q(c.column);
    r["slope"] = number(c.fit.slope);
    r["se_slope"] = number(c.fit.se_slope);
    r["intercept"] = number(c.fit.intercept);
    r["r2"] = number(c.fit.r2);
    r["p"] = number(c.fit.p_slope);
    regs.append(r);
  }
  o["regressions"] = regs;
  return o;
}

}  // namespace

std::string to_json(const LoopResult& r, const stats::MeasuredDataset& data) {
  QJsonObject o;
  o["model"] = q(r.model);
  o["n_runs"] = static_cast<int>(r.n_runs);
  o["cross_validation"] = q(r.cross_validation);
  o["loss"] = "Huber (1.345 robust sigma) in every fit; outliers reported, not removed";
  o["residual"] = "measured - predicted, kN/cm; bias = mean residual";
  o["before"] = stage_json(r.before);
  if (r.calibrated) {
    QJsonObject c = stage_json(*r.calibrated);
    add_parameters(c, r.calibrated->calibration);
    c["meaning"] = q(r.calibration_meaning);
    o["calibrated"] = c;
  } else {
    o["calibrated"] = QJsonValue();
  }
  QJsonObject after = stage_json(r.after);
  add_parameters(after, r.after.calibration);
  o["after"] = after;

  QJsonArray effects;
  for (const auto& e : r.effects) {
    QJsonObject x;
    x["name"] = q(e.name);
    add_parameters(x, e.parameters);
    QJsonObject notes;
    for (const auto& [k, v] : e.notes) notes[q(k)] = q(v);
    if (!notes.isEmpty()) x["notes"] = notes;
    QJsonObject ev;
    ev["cv_rmse_before"] = number(e.cv_rmse_before);
    ev["cv_rmse_after"] = number(e.cv_rmse_after);
    ev["p"] = number(e.p);
    ev["cv_robust_rmse_before"] = number(e.cv_robust_before);
    ev["cv_robust_rmse_after"] = number(e.cv_robust_after);
    ev["aicc_before"] = number(e.aicc_before);
    ev["aicc_after"] = number(e.aicc_after);
    x["evidence"] = ev;
    x["after"] = metrics_json(e.after);
    x["meaning"] = q(e.meaning);
    x["signature"] = q(e.signature);
    x["extension"] = q(e.extension);
    effects.append(x);
  }
  o["effects"] = effects;
  QJsonArray rejected;
  for (const auto& x : r.rejected) rejected.append(QJsonObject{{"name", q(x.name)}, {"reason", q(x.reason)}});
  o["rejected"] = rejected;
  QJsonArray confounded;
  for (const auto& g : r.confounded) {
    QJsonArray a;
    for (const auto& n : g) a.append(q(n));
    confounded.append(a);
  }
  o["confounded"] = confounded;
  if (r.unexplained) {
    const auto& u = *r.unexplained;
    QJsonObject x;
    x["reason"] = q(u.reason);
    x["closest_effect"] = q(u.closest_effect);
    x["needs"] = q(u.needs);
    add_parameters(x, u.parameters);
    x["cv_robust_rmse_current"] = number(u.cv_robust_current);
    x["cv_robust_rmse_closest"] = number(u.cv_robust_closest);
    x["cv_robust_rmse_best_plausible"] = number(u.cv_robust_best_plausible);
    QJsonArray cells;
    for (const auto& c : u.residuals)
      cells.append(QJsonObject{{"speed_kph", c.speed_kph},
                               {"rake_deg", c.rake_deg},
                               {"depth_cm", c.depth_cm},
                               {"runs", static_cast<qint64>(c.runs)},
                               {"mean_residual_kN_per_cm", number(c.mean_kN_per_cm)},
                               {"sd_residual_kN_per_cm", number(c.sd_kN_per_cm)}});
    x["residual_table"] = cells;
    o["unexplained"] = x;
  } else {
    o["unexplained"] = QJsonValue();
  }

  const auto res_after = residuals(data, r.after.predicted);
  QJsonArray outliers;
  for (auto i : r.outliers)
    outliers.append(QJsonObject{{"line", static_cast<qint64>(data.runs[i].line)}, {"residual_kN_per_cm", number(res_after[i])}});
  o["outliers"] = outliers;

  QJsonObject structure;
  for (const auto& [stage, s] : r.structure) structure[q(stage)] = structure_json(s);
  o["residual_structure"] = structure;

  QJsonArray runs;
  for (std::size_t i = 0; i < data.runs.size(); ++i) {
    const auto& run = data.runs[i];
    QJsonObject x;
    x["line"] = static_cast<qint64>(run.line);
    x["block"] = run.treatment.block;
    x["speed_kph"] = run.treatment.speed_kph;
    x["rake_deg"] = run.treatment.rake_deg;
    x["depth_cm"] = run.treatment.depth_cm;
    x["measured_kN_per_cm"] = number(run.measured_kN_per_cm);
    x["predicted_before"] = number(r.before.predicted[i]);
    x["residual_before"] = number(run.measured_kN_per_cm - r.before.predicted[i]);
    if (r.calibrated) {
      x["predicted_calibrated"] = number(r.calibrated->predicted[i]);
      x["residual_calibrated"] = number(run.measured_kN_per_cm - r.calibrated->predicted[i]);
    }
    x["predicted_after"] = number(r.after.predicted[i]);
    x["residual_after"] = number(res_after[i]);
    x["cv_residual_after"] = number(run.measured_kN_per_cm - r.after.cv_predicted[i]);
    runs.append(x);
  }
  o["runs"] = runs;
  return QJsonDocument(o).toJson(QJsonDocument::Indented).toStdString();
}

}  // namespace draftlab::loop

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>

#include "command.hpp"
#include "model_catalogue.hpp"
#include "ranks.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/loop/html.hpp"
#include "draftlab/loop/loop.hpp"
#include "draftlab/report/gui.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/models/predict_table.hpp"
#include "draftlab/scenario/calibration.hpp"

namespace draftlab::app {

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',' || c == ' ') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  return out;
}

void print_summary(const loop::LoopResult& r) {
  auto line = [](const char* label, const loop::Metrics& m) {
    std::printf("%-11s rmse %.4f  mae %.4f  bias %+.4f  r2 %.4f  cv_rmse %.4f kN/cm\n", label, m.rmse, m.mae, m.bias,
                m.r2, m.cv_rmse);
  };
  std::printf("model %s, %zu runs, cross-validation: %s\n", r.model.c_str(), r.n_runs, r.cross_validation.c_str());
  line("before", r.before.metrics);
  if (r.calibrated) {
    line("calibrated", r.calibrated->metrics);
    for (const auto& p : r.calibrated->calibration)
      std::printf("  %s = %.4g +- %.2g %s%s\n", p.name.c_str(), p.value, p.standard_error, p.unit.c_str(),
                  p.at_bound ? " (at a bound of its range)" : "");
  }
  for (const auto& e : r.effects) {
    std::printf("+ %s (p = %.3g, cv_rmse %.4f -> %.4f):", e.name.c_str(), e.p, e.cv_rmse_before, e.cv_rmse_after);
    for (const auto& p : e.parameters)
      std::printf(" %s = %.4g +- %.2g%s", p.name.c_str(), p.value, p.standard_error, p.at_bound ? " (at a bound)" : "");
    std::printf("\n");
  }
  line("after", r.after.metrics);
  for (const auto& x : r.rejected) std::printf("- %s: %s\n", x.name.c_str(), x.reason.c_str());
  if (r.unexplained) {
    std::printf("%s\nresidual (measured - predicted) per treatment, kN/cm:\n  speed_kph rake_deg depth_cm runs mean     sd\n",
                r.unexplained->reason.c_str());
    for (const auto& c : r.unexplained->residuals)
      std::printf("  %9g %8g %8g %4zu %+.4f  %.4f\n", c.speed_kph, c.rake_deg, c.depth_cm, c.runs, c.mean_kN_per_cm,
                  c.sd_kN_per_cm);
  }
}

// The loop closed on the DEM: the effects fitted on its table are put into the DEM itself and
// the treatments they change simulated again (cached), with the table's calibration scale:
// the tine at its working depth (attained_depth), a bed per soil strength (spatial_strength, as
// the bond strength: surface energy x the fitted ratio, an assumption: the bed's strength is taken
// to follow its JKR surface energy), a layered bed (soil_layer: below the fitted depth the bond
// x the fitted ratio) and soil-tine adhesion (tool_adhesion, as a soil-tine surface energy:
// scenario::tool_surface_energy_for_adhesion_J_per_m2). Additive terms (instrument drift,
// inertia) are kept as fitted.
struct SimulatedStage {
  std::vector<double> predicted;
  loop::Metrics metrics;  // in sample: the scale and effect sizes were fitted on these runs
  std::vector<std::string> simulated, not_simulated, kept;
  int computed = 0, reused = 0;
  std::string not_ready;  // a re-simulated pass that is not steady: the stage has no figures
  std::optional<double> layer_bond_ratio;  // the layered bed's bond ratio used
  std::string layer_note;                  // how it was matched to the table's draft ratio
};

// The secant step's reach for a layer's bond ratio: twice the table's widest draft ratio (5).
constexpr double kMaxLayerBondRatio = 10.0;

// What makes one DEM model of the simulated stage: its bed (strength, layer) and its tine's adhesion.
struct DemVariant {
  double strength_ratio = 1.0;
  std::optional<double> layer_depth_cm;
  double layer_ratio = 1.0;
  double adhesion_kPa = 0.0;
  auto operator<=>(const DemVariant&) const = default;
};

double rounded(double x) { return std::round(x * 1e6) / 1e6; }

std::shared_ptr<const DraftModel> dem_variant_model(const SelectedModel& m, const DemVariant& v) {
  if (v == DemVariant{}) return m.model;
  auto o = m.dem_options;
  if (v.strength_ratio != 1.0) {
    scenario::Calibration c;
    c.contact = m.dem->contact();
    c.contact.surface_energy_J_per_m2 *= v.strength_ratio;
    c.fidelity = m.dem_options.fidelity;
    c.method = "loop-strength-ratio";
    c.engine_version = DRAFTLAB_VERSION;
    c.note = "surface energy x " + std::to_string(v.strength_ratio) + " for the loop's spatial_strength";
    const auto dir = m.dem_options.cache_dir / "loop-strength";
    std::filesystem::create_directories(dir);
    char name[64];
    std::snprintf(name, sizeof name, "ratio_%.6f.txt", v.strength_ratio);
    scenario::write_calibration(dir / name, c);
    o.calibration = dir / name;
  }
  if (v.layer_depth_cm) o.layer = scenario::DemModelOptions::Layer{*v.layer_depth_cm, v.layer_ratio};
  if (v.adhesion_kPa > 0) o.tool_adhesion_kPa = v.adhesion_kPa;
  return std::make_shared<scenario::DemDraftModel>(o);
}

std::optional<SimulatedStage> simulate_effects(const SelectedModel& m, const loop::LoopResult& r,
                                               const stats::MeasuredDataset& data, const loop::Baseline& baseline,
                                               bool& stop) {
  SimulatedStage out;
  bool depth = false, strength = false, layer = false, adhesion = false;
  for (const auto& e : r.effects) {
    if (e.name == "attained_depth") depth = true, out.simulated.push_back(e.name + " (the tine at its working depth)");
    else if (e.name == "spatial_strength")
      strength = true, out.simulated.push_back(e.name + " (a bed per strength: surface energy x ratio)");
    else if (e.name == "soil_layer")
      layer = true, out.simulated.push_back(e.name + " (a layered bed: surface energy x a bond ratio below the depth)");
    else if (e.name == "tool_adhesion")
      adhesion = true, out.simulated.push_back(e.name + " (soil-tine adhesion: a JKR surface energy on the tine)");
    else out.kept.push_back(e.name + " (additive, as fitted)");
  }
  if (!depth && !strength && !layer && !adhesion) return std::nullopt;
  const auto plans = loop::final_plans(r, data, baseline);
  double scale = 1.0;
  if (r.after.calibration.size() == 1 && r.after.calibration[0].name == "strength_scale")
    scale = r.after.calibration[0].value;

  // One pass of the simulated stage: a model per bed and tine (a variant each), the runs it
  // predicts; the layer's bond ratio is `bond` (the table's draft ratio unless given).
  DemShare shared(m, "loop");
  auto simulate = [&](std::optional<double> bond, bool& estimate_only) {
    std::map<DemVariant, std::vector<std::size_t>> by_variant;
    std::vector<Treatment> asked(data.runs.size());
    for (std::size_t i = 0; i < data.runs.size(); ++i) {
      asked[i] = data.runs[i].treatment;
      if (depth && plans[i].working_depth_cm != asked[i].depth_cm) asked[i].attained_depth_cm = plans[i].working_depth_cm;
      DemVariant v;
      if (strength) v.strength_ratio = rounded(plans[i].strength_ratio);
      if (layer && plans[i].layer_depth_cm && plans[i].layer_strength_ratio != 1.0)
        v.layer_depth_cm = rounded(*plans[i].layer_depth_cm), v.layer_ratio = rounded(bond.value_or(plans[i].layer_strength_ratio));
      if (adhesion) v.adhesion_kPa = rounded(std::max(0.0, plans[i].adhesion_kPa));
      by_variant[v].push_back(i);
    }
    std::vector<Treatment> all;
    int variant_no = 0;
    for (const auto& [variant, runs] : by_variant) {
      for (auto i : runs) {
        Treatment t = asked[i];
        t.block = variant_no;  // distinct per bed for the count
        all.push_back(t);
      }
      ++variant_no;
    }
    // A bed per strength and layer; the tine's adhesion shares its bed.
    std::set<std::tuple<double, std::optional<double>, double>> beds;
    for (const auto& [v, runs] : by_variant) beds.insert({v.strength_ratio, v.layer_depth_cm, v.layer_ratio});
    const DemCost cost = dem_cost(m.dem_options.fidelity, all, static_cast<int>(beds.size()), m.dem_options.beds);
    if (std::FILE* to = rank0_stderr()) std::fprintf(to, "draftlab loop: simulating the effects on the dem: %s\n", cost.text.c_str());
    std::vector<double> predicted(data.runs.size(), 0.0);
    if (m.estimate_only) {
      estimate_only = true;
      return predicted;
    }
    // Every variant's model first, so that the ranks share all their treatments at once.
    std::vector<std::shared_ptr<const DraftModel>> models;
    std::vector<DemWork> work;
    for (const auto& [variant, runs] : by_variant) {
      const std::shared_ptr<const DraftModel> model = dem_variant_model(m, variant);
      models.push_back(model);
      DemWork w{dynamic_cast<const scenario::DemDraftModel*>(model.get()), {}};
      for (auto i : runs) w.treatments.push_back(asked[i]);
      work.push_back(std::move(w));
    }
    shared.run_all(work, m.soil);
    std::size_t stage = 0;
    for (const auto& [variant, runs] : by_variant) {
      const auto& model = models[stage];
      const auto& ts = work[stage++].treatments;
      const auto rows = models::predict_table(*model, ts, m.soil);
      for (std::size_t k = 0; k < runs.size(); ++k)
        predicted[runs[k]] =
            scale * units::specific_draft_kN_per_cm(rows[k].prediction.draft_kN, rows[k].treatment.width_cm) +
            plans[runs[k]].added_kN_per_cm;
      if (const auto* d = dynamic_cast<const scenario::DemDraftModel*>(model.get())) {
        out.computed += d->stats().computed;
        out.reused += d->stats().reused;
      }
    }
    return predicted;
  };
  try {
    out.predicted = simulate(std::nullopt, stop);
    if (stop) return std::nullopt;
    // The table's ratio scales the draft below the layer; the bond ratio that does so in the DEM
    // is not the same number. One secant step on the mean residual of the runs below the layer,
    // from the plain DEM (bond 1: the calibrated table) to the first simulation (bond = k).
    std::vector<std::size_t> below;
    double k = 1.0, z = 0.0;
    for (std::size_t i = 0; i < data.runs.size(); ++i)
      if (layer && plans[i].layer_depth_cm && plans[i].working_depth_cm > *plans[i].layer_depth_cm)
        below.push_back(i), k = plans[i].layer_strength_ratio, z = *plans[i].layer_depth_cm;
    if (!below.empty() && k > 1.0) {
      auto mean_residual = [&](const std::function<double(std::size_t)>& predicted) {
        double sum = 0;
        for (auto i : below) sum += data.runs[i].measured_kN_per_cm - predicted(i);
        return sum / static_cast<double>(below.size());
      };
      const double m_plain = mean_residual([&](std::size_t i) { return scale * r.before.predicted[i] + plans[i].added_kN_per_cm; });
      const double m_k = mean_residual([&](std::size_t i) { return out.predicted[i]; });
      if (m_plain != m_k) {
        const double bond = std::clamp(1.0 + (k - 1.0) * m_plain / (m_plain - m_k), 1.0, kMaxLayerBondRatio);
        if (std::abs(bond - k) > 1e-3 * k) {
          char note[400];
          out.layer_bond_ratio = k;
          try {
            const std::vector<double> second = simulate(bond, stop);
            const double m_bond = mean_residual([&](std::size_t i) { return second[i]; });
            std::snprintf(note, sizeof note,
                          "soil_layer's bond below %.3g cm: x%.3g (the table's draft ratio) left %+.4f kN/cm below "
                          "the layer, x%.3g (one secant step) %+.4f",
                          z, k, m_k, bond, m_bond);
            if (std::abs(m_bond) < std::abs(m_k)) out.predicted = second, out.layer_bond_ratio = bond;
          } catch (const scenario::UnsteadyDraft& e) {
            std::snprintf(note, sizeof note,
                          "soil_layer's bond below %.3g cm: x%.3g (the table's draft ratio) left %+.4f kN/cm below "
                          "the layer; x%.3g (one secant step) is not ready: %s",
                          z, k, m_k, bond, e.what());
          }
          out.layer_note = note;
        }
      }
    }
  } catch (const scenario::UnsteadyDraft& e) {
    out.not_ready = e.what();
    return out;
  }
  shared.report(rank0_stderr(), DemShare::OneRank::nothing);
  out.metrics = loop::metrics_of(data, out.predicted, out.predicted);
  return out;
}

// The loop's effects by name, for the help and the refusal of an unknown one.
std::string effect_list() {
  std::string s;
  for (const auto& name : loop::effect_names()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

// The JSON with the simulated stage added.
std::string with_simulated(const std::string& json, const SimulatedStage& s) {
  QJsonObject o = QJsonDocument::fromJson(QByteArray::fromStdString(json)).object();
  QJsonObject x;
  if (!s.not_ready.empty()) {
    x["not_ready"] = QString::fromStdString(s.not_ready);
  } else {
    x["rmse"] = s.metrics.rmse;
    x["mae"] = s.metrics.mae;
    x["bias"] = s.metrics.bias;
    x["r2"] = s.metrics.r2;
  }
  x["note"] = "in sample: the DEM re-simulated with the effects fitted on its table, times the table's strength scale";
  QJsonArray sim, not_sim, kept;
  for (const auto& v : s.simulated) sim.append(QString::fromStdString(v));
  for (const auto& v : s.not_simulated) not_sim.append(QString::fromStdString(v));
  for (const auto& v : s.kept) kept.append(QString::fromStdString(v));
  x["simulated"] = sim;
  x["not_simulated"] = not_sim;
  x["kept_as_fitted"] = kept;
  if (s.layer_bond_ratio) x["layer_bond_ratio"] = *s.layer_bond_ratio;
  if (!s.layer_note.empty()) x["layer_note"] = QString::fromStdString(s.layer_note);
  x["dem_runs_simulated"] = s.computed;
  x["dem_runs_from_cache"] = s.reused;
  if (s.not_ready.empty()) {
    QJsonArray predicted;
    for (double v : s.predicted) predicted.append(v);
    x["predicted"] = predicted;
  }
  o["simulated"] = x;
  return QJsonDocument(o).toJson(QJsonDocument::Indented).toStdString();
}

}  // namespace

int cmd_loop(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"measured", "measured dataset (block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm, other columns)", "FILE"});
  add_model_options(p, "");
  p.addOption({"predicted",
               "predictions to extend: a CSV with the treatment columns and predicted_kN_per_cm (the measured file "
               "itself to use its own predicted_kN_per_cm column)",
               "FILE"});
  p.addOption({"attained", "side table of attained depths (rake_deg,nominal_depth_cm,attained_depth_cm)", "FILE"});
  p.addOption({"json", "write the result as JSON to FILE", "FILE"});
  p.addOption({"html", "write an HTML page with the residual plots into DIR", "DIR"});
  p.addOption({"no-calibration", "skip the calibration stage (the model's soil strength as given)"});
  p.addOption({"effects", "only try these effects (comma-separated names)", "LIST"});
  p.addOption({"simulate-effects",
               "dem: put the effects found into the DEM and simulate the treatments they change (the default)"});
  p.addOption({"no-simulate-effects", "dem: report the effects fitted on its table only"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     QString::fromStdString("Closed loop: residuals of a model against measured draft, the model's "
                                            "soil strength recalibrated, then effects the model lacks (" +
                                            effect_list() +
                                            ") added while they lower the cross-validated error; errors before "
                                            "and after."),
                     status))
    return status;
  return guarded("loop", [&] {
    const std::string measured_path = to_std(required_value(p, "measured"));
    const std::string json_path = to_std(required_value(p, "json"));
    if (p.isSet("predicted") == p.isSet("model"))
      throw InputError({"", std::nullopt, "--model"}, "give either --model NAME or --predicted FILE");
    stats::MeasuredDataset data = stats::read_measured(measured_path);
    if (p.isSet("attained")) stats::join_attained_depths(data, csv::read_file(to_std(p.value("attained"))));

    std::unique_ptr<loop::Baseline> baseline;
    std::optional<SelectedModel> simulation;
    if (p.isSet("simulate-effects") && p.isSet("no-simulate-effects"))
      throw InputError({"", std::nullopt, "--simulate-effects"}, "give --simulate-effects or --no-simulate-effects");
    if (p.isSet("model")) {
      const SelectedModel m = select_model(p, to_std(p.value("model")), "loop", rank0_stderr());
      if (m.inputs.simulation) {
        // A simulation cannot be re-run at every evaluation of every fit: each treatment is
        // simulated once (cached) and the loop extends that table; the model ignores the Soil,
        // so its calibration is a strength scale on the predictions.
        std::vector<Treatment> nominal;
        for (const auto& run : data.runs) nominal.push_back(run.treatment);
        if (!announce_cost(m, nominal, "loop", rank0_stderr())) return 0;
        // With several ranks, each simulates its share; all then read every result alike.
        DemShare shared(m, "loop");
        if (m.dem) shared.run_all({{m.dem, nominal}}, m.soil);
        const auto rows = models::predict_table(*m.model, nominal, m.soil);
        shared.report(rank0_stderr(), DemShare::OneRank::cache_use);
        for (std::size_t i = 0; i < rows.size(); ++i)
          data.runs[i].predicted_kN_per_cm =
              units::specific_draft_kN_per_cm(rows[i].prediction.draft_kN, rows[i].treatment.width_cm);
        if (std::FILE* to = rank0_stderr())
          std::fprintf(to,
                       "draftlab loop: %s reads no Soil (%s): its calibration here is one strength_scale on its "
                       "predictions\n",
                       m.name.c_str(), m.inputs.other.c_str());
        baseline = loop::table_baseline(data, m.name);
        if (m.dem && !p.isSet("no-simulate-effects")) simulation = m;
      } else {
        baseline = loop::model_baseline(m.model, m.soil, data);
      }
    } else {
      const std::string predicted_path = to_std(p.value("predicted"));
      std::error_code ec;
      if (!std::filesystem::equivalent(predicted_path, measured_path, ec))
        stats::join_predictions(data, csv::read_file(predicted_path));
      else if (!data.has_predictions())
        throw InputError({measured_path, std::nullopt, "predicted_kN_per_cm"},
                         "the file has no predicted_kN_per_cm column to extend");
      baseline = loop::table_baseline(data, std::filesystem::path(predicted_path).filename().string());
    }

    loop::LoopOptions options;
    options.calibrate = !p.isSet("no-calibration");
    if (p.isSet("effects")) {
      options.effects = split_list(to_std(p.value("effects")));
      const auto known = loop::effect_names();
      for (const auto& e : options.effects)
        if (std::find(known.begin(), known.end(), e) == known.end())
          throw InputError({"", std::nullopt, "--effects"}, "unknown effect '" + e + "' (" + effect_list() + ")");
    }
    const auto result = loop::run_loop(data, *baseline, options);
    std::string json = loop::to_json(result, data);
    std::optional<SimulatedStage> simulated;
    if (simulation) {
      bool stop = false;
      simulated = simulate_effects(*simulation, result, data, *baseline, stop);
      if (stop) return 0;  // --estimate-cost
      if (simulated) json = with_simulated(json, *simulated);
    }
    if (!team().root()) return 0;  // rank 0 writes the outputs (every rank computed the same)
    write_file_replacing(json_path, json, "--json");
    if (p.isSet("html")) {
      const report::GuiSession gui;
      loop::write_html(result, data, to_std(p.value("html")));
    }
    print_summary(result);
    if (simulated && !simulated->not_ready.empty()) {
      std::printf("simulated   not ready: %s\n", simulated->not_ready.c_str());
      for (const auto& s : simulated->simulated) std::printf("  asked: %s\n", s.c_str());
    } else if (simulated) {
      const auto& m = simulated->metrics;
      std::printf("simulated   rmse %.4f  mae %.4f  bias %+.4f  r2 %.4f (in sample; dem %d simulated, %d cached)\n",
                  m.rmse, m.mae, m.bias, m.r2, simulated->computed, simulated->reused);
      for (const auto& s : simulated->simulated) std::printf("  simulated: %s\n", s.c_str());
      for (const auto& s : simulated->not_simulated) std::printf("  not simulated: %s\n", s.c_str());
      for (const auto& s : simulated->kept) std::printf("  kept: %s\n", s.c_str());
      if (!simulated->layer_note.empty()) std::printf("  %s\n", simulated->layer_note.c_str());
    } else if (simulation && !result.effects.empty()) {
      std::printf("simulated   none: no effect found that the DEM can carry (attained_depth, spatial_strength)\n");
    }
    return 0;
  });
}

}  // namespace draftlab::app

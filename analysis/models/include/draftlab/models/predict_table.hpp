#pragma once
// Predictions for a table of treatments, shared by `draftlab predict` and the closed loop,
// with the power figures a farm manager sizes a tractor from.
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/core/treatment.hpp"

namespace draftlab::models {

struct PredictedRow {
  Treatment treatment;
  DraftPrediction prediction;       // empty when not ready
  std::optional<std::string> not_ready;  // why the model has no figure for it (PredictionNotReady)
};

// One row per input treatment, in order; each distinct treatment (levels and working depth)
// is computed once. A treatment the model could not bring to a figure (PredictionNotReady) is
// thrown on, unless `keep_not_ready`: then its row says why and the others go on.
std::vector<PredictedRow> predict_table(const DraftModel& model, const std::vector<Treatment>& treatments,
                                        const Soil& soil, bool keep_not_ready = false);

// The power chain of ASAE D497 (section "Tractor performance"): the implement needs drawbar
// power D v; the tractor delivers it at a power-delivery efficiency (drawbar / PTO power) that
// depends on the tractor and the soil surface. Default 0.72: two-wheel-drive tractor on firm
// (untilled) soil, as recalled from D497 [M]; the other recalled values are 0.87 on concrete,
// 0.67 on tilled and 0.55 on soft soil.
struct PowerAssumptions {
  double power_delivery_efficiency = 0.72;
  std::optional<double> tractor_pto_kW;  // when given, the share of it the implement takes
};

struct PowerFigures {
  double drawbar_power_kW = 0.0;                    // D v
  double pto_power_kW = 0.0;                        // D v / efficiency: the tractor (PTO) power to pull it
  double work_rate_ha_per_h = 0.0;                  // theoretical field capacity w v / 10 (w in m, v in km/h)
  std::optional<double> drawbar_energy_kWh_per_ha;  // D v / work rate (none at zero speed)
  std::optional<double> pto_energy_kWh_per_ha;
  std::optional<double> tractor_share;  // pto_power_kW / tractor_pto_kW
};

PowerFigures power_figures(double draft_kN, const Treatment& treatment, const PowerAssumptions& power);

// CSV: block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm,predicted_kN,model,width_cm,
// working_depth_cm, [predicted_low_kN,predicted_high_kN,] the models' details (sorted by name),
// then drawbar_power_kW,pto_power_kW,work_rate_ha_per_h,drawbar_energy_kWh_per_ha,
// pto_energy_kWh_per_ha[,tractor_share][,not_ready]. block is empty for treatments without one; a
// row that is not ready has its treatment columns, the model and the reason in not_ready, and every
// figure empty.
void write_predictions_csv(std::ostream& out, const std::string& model_name,
                           const std::vector<PredictedRow>& rows, const PowerAssumptions& power);

// Errors of predicted against measured values: RMSE, MAE, bias (mean of predicted - measured)
// and R^2 = 1 - SS_res / SS_tot about the measured mean (not a regression fit: it goes negative
// for a model worse than the mean); correlation is Pearson's r, which shows whether a model gets
// the pattern across treatments right even where its level is wrong.
struct ErrorSummary {
  std::size_t n = 0;
  double rmse = 0.0;
  double mae = 0.0;
  double bias = 0.0;
  double r_squared = 0.0;
  double correlation = 0.0;
};
ErrorSummary summarise_errors(const std::vector<double>& measured, const std::vector<double>& predicted);

}  // namespace draftlab::models

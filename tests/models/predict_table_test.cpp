#include "draftlab/models/predict_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/models/registry.hpp"

using namespace draftlab;
using namespace draftlab::models;

namespace {

// Counts calls, to see that predict_table computes each distinct treatment once.
class CountingModel : public DraftModel {
 public:
  mutable int calls = 0;
  std::string name() const override { return "counting"; }
  DraftPrediction predict(const Treatment& t, const Soil&) const override {
    ++calls;
    DraftPrediction p;
    p.draft_kN = t.working_depth_cm() / 10.0;
    p.details["z_depth"] = t.working_depth_cm();
    return p;
  }
};

// Has no figure for treatments deeper than 30 cm (as a DEM pass that never steadies).
class NotReadyBelow30Model : public CountingModel {
 public:
  DraftPrediction predict(const Treatment& t, const Soil& soil) const override {
    if (t.working_depth_cm() > 30) throw PredictionNotReady("not steady at " + std::to_string(t.working_depth_cm()));
    return CountingModel::predict(t, soil);
  }
};

Treatment tine(int block, double depth_cm, double speed_kph = 3.6) {
  Treatment t;
  t.block = block;
  t.speed_kph = speed_kph;
  t.rake_deg = 45;
  t.depth_cm = depth_cm;
  return t;
}

}  // namespace

TEST(Registry, KnowsTheAnalyticalModelsAndRefusesTheRest) {
  for (const char* name : {"mckyes", "mckyes-perumpral", "godwin", "asabe", "asabe-chisel", "analytical"})
    EXPECT_NE(make_model(name), nullptr) << name;
  EXPECT_EQ(make_model("analytical")->name(), kDefaultAnalyticalModel);
  EXPECT_THROW(make_model("magic"), InputError);
  try {
    make_model("dem");
    FAIL();
  } catch (const InputError&) {
    FAIL() << "dem is known, not bad input";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the DEM model is not available in this build");
  }
}

TEST(Registry, ARegisteredModelReplacesItsPlaceholder) {
  auto registry = analytical_models();
  registry.add("dem", "test stand-in", [] { return std::make_unique<CountingModel>(); }, ModelInputs{});
  EXPECT_EQ(registry.make("dem")->name(), "counting");
}

TEST(PredictTable, OneRowPerInputEachTreatmentComputedOnce) {
  CountingModel model;
  const std::vector<Treatment> in = {tine(1, 15), tine(2, 15), tine(1, 25), tine(3, 15)};
  const auto rows = predict_table(model, in, Soil{});
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(model.calls, 2);  // blocks share a prediction; depths do not
  EXPECT_EQ(rows[1].treatment.block, 2);
  EXPECT_DOUBLE_EQ(rows[2].prediction.draft_kN, 2.5);
  auto attained = tine(1, 25);
  attained.attained_depth_cm = 20;
  const auto with_attained = predict_table(model, {tine(1, 25), attained}, Soil{});
  EXPECT_DOUBLE_EQ(with_attained[1].prediction.draft_kN, 2.0);
}

TEST(PowerFigures, FollowFromForceTimesSpeedAndTheWorkedArea) {
  // Source: P = D v (2 kN at 3.6 km/h = 1 m/s: 2 kW); PTO power = P / 0.72; work rate for a 5 cm
  // tine at 3.6 km/h: 0.05 x 3.6 / 10 = 0.018 ha/h; energy per hectare = D x (10^4 m^2 / w) =
  // 2 kN x 200 km = 400 MJ = 111.11 kWh.
  const auto f = power_figures(2.0, tine(1, 20), PowerAssumptions{0.72, 40.0});
  EXPECT_NEAR(f.drawbar_power_kW, 2.0, 1e-12);
  EXPECT_NEAR(f.pto_power_kW, 2.0 / 0.72, 1e-12);
  EXPECT_NEAR(f.work_rate_ha_per_h, 0.018, 1e-12);
  EXPECT_NEAR(*f.drawbar_energy_kWh_per_ha, 400000.0 / 3600.0, 1e-9);
  EXPECT_NEAR(*f.pto_energy_kWh_per_ha, 400000.0 / 3600.0 / 0.72, 1e-9);
  EXPECT_NEAR(*f.tractor_share, 2.0 / 0.72 / 40.0, 1e-12);
  const auto at_rest = power_figures(2.0, tine(1, 20, 0.0), PowerAssumptions{});
  EXPECT_FALSE(at_rest.drawbar_energy_kWh_per_ha.has_value());
  EXPECT_THROW(power_figures(2.0, tine(1, 20), PowerAssumptions{1.5, std::nullopt}), InputError);
}

TEST(PredictionsCsv, KeepsTheBlockAndNamesTheColumns) {
  CountingModel model;
  const auto rows = predict_table(model, {tine(2, 15), tine(0, 25)}, Soil{});
  std::ostringstream out;
  write_predictions_csv(out, model.name(), rows, PowerAssumptions{});
  const auto t = csv::parse(out.str(), "out.csv");
  const std::vector<std::string> first = {"block",    "speed_kph",           "rake_deg",
                                          "depth_cm", "predicted_kN_per_cm", "predicted_kN"};
  ASSERT_GE(t.header.size(), first.size());
  EXPECT_TRUE(std::equal(first.begin(), first.end(), t.header.begin()));
  EXPECT_TRUE(t.column("z_depth") && t.column("drawbar_power_kW") && t.column("pto_energy_kWh_per_ha"));
  EXPECT_FALSE(t.column("tractor_share"));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.cell(0, 0), "2");
  EXPECT_EQ(t.cell(1, 0), "");  // no block in the input
  EXPECT_DOUBLE_EQ(t.number(0, *t.column("predicted_kN_per_cm")), 1.5 / 5.0);
  // and the treatments read back from the output are the ones predicted
  const auto back = csv::read_treatments(t);
  EXPECT_TRUE(back[0].same_levels(tine(2, 15)));
}

TEST(ErrorSummary, HandExample) {
  // Source: hand computation: errors (p - m) = 1, -1, 2 -> RMSE sqrt(6/3) = 1.41421, MAE 4/3,
  // bias 2/3; measured 1, 2, 3 has SS_tot 2, so R^2 = 1 - 6/2 = -2; predicted 2, 1, 5 (mean 8/3)
  // has SS 78/9 and cross-products with the measured 3, so r = 3 / sqrt(2 x 78/9) = 0.72058.
  const auto s = summarise_errors({1, 2, 3}, {2, 1, 5});
  EXPECT_EQ(s.n, 3u);
  EXPECT_NEAR(s.rmse, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.mae, 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.bias, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.r_squared, -2.0, 1e-12);
  EXPECT_NEAR(s.correlation, 3.0 / std::sqrt(2.0 * 78.0 / 9.0), 1e-12);
}

TEST(ErrorSummary, ThesisEdemColumnMatchesTheReferenceScript) {
  // Source: tests/models/reference/analytical_reference.R on Appendix B (thesis EDEM against
  // measured, kN/cm): n 96, RMSE 0.099509, MAE 0.058333, bias -0.006250, R^2 0.985962, r 0.993116.
  const auto t =
      csv::read_file(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv");
  std::vector<double> measured, predicted;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    measured.push_back(t.number(r, t.require_column("measured_kN_per_cm")));
    predicted.push_back(t.number(r, t.require_column("predicted_kN_per_cm")));
  }
  const auto s = summarise_errors(measured, predicted);
  EXPECT_EQ(s.n, 96u);
  EXPECT_NEAR(s.rmse, 0.099509, 1e-6);
  EXPECT_NEAR(s.mae, 0.058333, 1e-6);
  EXPECT_NEAR(s.bias, -0.006250, 1e-6);
  EXPECT_NEAR(s.r_squared, 0.985962, 1e-6);
  EXPECT_NEAR(s.correlation, 0.993116, 1e-6);
}

TEST(PredictTable, ATreatmentNotReadyIsThrownOnOrKeptAsARowThatSaysWhy) {
  NotReadyBelow30Model model;
  const std::vector<Treatment> in = {tine(1, 15), tine(1, 40), tine(2, 40), tine(2, 15)};
  EXPECT_THROW(predict_table(model, in, Soil{}), PredictionNotReady);
  const auto rows = predict_table(model, in, Soil{}, true);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_FALSE(rows[0].not_ready);
  ASSERT_TRUE(rows[1].not_ready);
  EXPECT_NE(rows[1].not_ready->find("not steady"), std::string::npos);
  EXPECT_TRUE(rows[2].not_ready);
  std::ostringstream out;
  write_predictions_csv(out, model.name(), rows, PowerAssumptions{});
  const auto t = csv::parse(out.str(), "out.csv");  // every row as wide as the header
  const auto why = t.column("not_ready");
  ASSERT_TRUE(why);
  EXPECT_EQ(t.cell(0, *why), "");
  EXPECT_DOUBLE_EQ(t.number(0, *t.column("predicted_kN_per_cm")), 1.5 / 5.0);
  // The not-ready row keeps its treatment and model, and holds no figure at all.
  EXPECT_EQ(t.cell(1, *t.column("depth_cm")), "40");
  EXPECT_EQ(t.cell(1, *t.column("model")), "counting");
  for (const char* figure : {"predicted_kN_per_cm", "predicted_kN", "z_depth", "drawbar_power_kW", "pto_energy_kWh_per_ha"})
    EXPECT_EQ(t.cell(1, *t.column(figure)), "") << figure;
  EXPECT_NE(t.cell(1, *why).find("not steady"), std::string::npos);
  // All ready: no not_ready column, as before.
  std::ostringstream ready;
  write_predictions_csv(ready, model.name(), predict_table(model, {tine(1, 15)}, Soil{}, true), PowerAssumptions{});
  EXPECT_FALSE(csv::parse(ready.str(), "ready.csv").column("not_ready"));
}

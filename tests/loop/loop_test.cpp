// The closed loop on synthetic experiments: a model's prediction plus one effect the loop is
// not told of, with noise and outliers. The loop must name the effect, recover its
// parameters within their uncertainty and lower the cross-validated error well below the
// calibrated model's; on pure noise it must add nothing.
//
// Sources of the numbers: every truth value is the test's own input (the effect's size); the
// tolerances are the fit's own standard errors (3 se) and, for the error ratios, the noise:
// once an effect is in, the cross-validated RMSE can fall no lower than the noise sigma.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "draftlab/loop/loop.hpp"
#include "synthetic.hpp"

namespace draftlab::loop {
namespace {

using testing::DesignRun;

// The model's declared soil, and the field's real one: the calibration stage must find the
// difference before any effect is claimed.
Soil declared_soil() {
  Soil s;
  s.cohesion_kPa = 20.0;
  s.friction_angle_deg = 20.0;
  return s;
}
Soil field_soil() {
  Soil s = declared_soil();
  s.cohesion_kPa = 24.0;
  s.friction_angle_deg = 17.0;
  return s;
}

constexpr double kSigma = 0.02;  // kN/cm, about 3% of the mean draft of the designs below

struct Outcome {
  stats::MeasuredDataset data;
  LoopResult result;
};

Outcome run(const std::vector<DesignRun>& design, const std::function<double(const DesignRun&)>& truth,
            testing::Noise noise, LoopOptions options = {}) {
  Outcome o;
  o.data = stats::parse_measured(testing::measured_csv(design, truth, noise), "synthetic.csv");
  auto model = std::make_shared<testing::WedgeTestModel>();
  const auto baseline = model_baseline(model, declared_soil(), o.data);
  o.result = run_loop(o.data, *baseline, options);
  return o;
}

void print(const LoopResult& r) {
  std::printf("before cv %.4f calibrated cv %.4f after cv %.4f (%s)\n", r.before.metrics.cv_rmse,
              r.calibrated ? r.calibrated->metrics.cv_rmse : -1.0, r.after.metrics.cv_rmse, r.cross_validation.c_str());
  for (const auto& e : r.effects) {
    std::printf("  + %s p=%.3g cv %.4f -> %.4f:", e.name.c_str(), e.p, e.cv_rmse_before, e.cv_rmse_after);
    for (const auto& p : e.parameters) std::printf(" %s=%.5g+-%.3g", p.name.c_str(), p.value, p.standard_error);
    std::printf("\n");
  }
  for (const auto& x : r.rejected) std::printf("  - %s: %s\n", x.name.c_str(), x.reason.c_str());
}

const FittedParameter& parameter(const LoopResult& r, const std::string& name) {
  for (const auto& e : r.effects)
    for (const auto& p : e.parameters)
      if (p.name == name) return p;
  throw std::out_of_range(name);
}

void expect_within_uncertainty(const LoopResult& r, const std::string& name, double truth) {
  const auto& p = parameter(r, name);
  ASSERT_TRUE(std::isfinite(p.standard_error)) << name;
  EXPECT_NEAR(p.value, truth, 3.0 * p.standard_error) << name << " se " << p.standard_error;
}

void expect_only(const LoopResult& r, const std::string& effect) {
  ASSERT_EQ(r.effects.size(), 1u);
  EXPECT_EQ(r.effects[0].name, effect);
}

std::vector<DesignRun> five_depths() { return testing::make_design({}); }

testing::Noise noisy() {
  testing::Noise n;
  n.sigma_kN_per_cm = kSigma;
  n.outlier_runs = {5, 77};
  return n;
}

testing::WedgeTestModel model;

TEST(Loop, PureNoiseAddsNothingAfterCalibration) {
  // The field's soil differs from the declared one and the attained-depth column says some
  // tines ran short, but the truth is the model at the nominal depth: nothing to add.
  auto design = five_depths();
  for (auto& r : design)
    if (r.treatment.rake_deg >= 60 && r.treatment.depth_cm >= 20) r.attained_depth_cm = r.treatment.depth_cm - 3;
  const auto o = run(design, [](const DesignRun& r) { return testing::specific(model, r.treatment, field_soil()); }, noisy());
  print(o.result);
  EXPECT_TRUE(o.result.effects.empty());
  ASSERT_TRUE(o.result.calibrated);
  // Calibration recovers the field's soil (the truth's input) within its uncertainty.
  const auto& cal = o.result.calibrated->calibration;
  EXPECT_NEAR(cal[0].value, 24.0, 3 * cal[0].standard_error);
  EXPECT_NEAR(cal[1].value, 17.0, 3 * cal[1].standard_error);
  // With the right soil the error left is the noise.
  EXPECT_LT(o.result.calibrated->metrics.cv_robust_rmse, 1.3 * kSigma);
}

TEST(Loop, FindsAttainedDepthAtTwoSizes) {
  for (double shortfall_cm : {3.0, 6.0}) {
    auto design = five_depths();
    for (auto& r : design)
      if (r.treatment.rake_deg >= 60 && r.treatment.depth_cm >= 20) r.attained_depth_cm = r.treatment.depth_cm - shortfall_cm;
    const auto o = run(design, [](const DesignRun& r) {
      return testing::specific(model, r.treatment, field_soil(), r.attained_depth_cm);
    }, noisy());
    print(o.result);
    expect_only(o.result, "attained_depth");
    expect_within_uncertainty(o.result, "shortfall_fraction", 1.0);
    EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
  }
}

// The truth: the field soil with a layer of strength ratio k from depth z (the layered draft's
// definition, effect.hpp: each depth band at its own strength).
std::function<double(const DesignRun&)> layered(double z_cm, double ratio) {
  return [z_cm, ratio](const DesignRun& r) {
    const Soil s = field_soil(), k = testing::scaled(s, ratio);
    if (r.treatment.depth_cm <= z_cm) return testing::specific(model, r.treatment, s);
    return testing::specific(model, r.treatment, s, z_cm) + testing::specific(model, r.treatment, k) -
           testing::specific(model, r.treatment, k, z_cm);
  };
}

TEST(Loop, FindsAStrongerLayerBelowAtTwoSizes) {
  struct Case {
    double depth_cm, ratio;
  };
  // A hardpan at 25 cm (strength x1.6), and a compacted subsoil from 17 cm (x2.2).
  for (const Case c : {Case{25.0, 1.6}, Case{17.0, 2.2}}) {
    const auto o = run(five_depths(), layered(c.depth_cm, c.ratio), noisy());
    print(o.result);
    expect_only(o.result, "soil_layer");
    expect_within_uncertainty(o.result, "depth_cm", c.depth_cm);
    expect_within_uncertainty(o.result, "strength_ratio", c.ratio);
    EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
    EXPECT_FALSE(o.result.unexplained);
  }
}

// Two depths only: the layer's depth anywhere between them fits alike, so its standard error is
// large and the ratio's, with the depth free, is too. A layer the F test and the cross-validation
// find must still be named: its ratio is tested with the depth held at its fit (Davies 1987).
TEST(Loop, FindsAStrongerLayerBelowWithOnlyTwoDepths) {
  testing::Design d;
  d.depths_cm = {10, 30};
  const auto o = run(testing::make_design(d), layered(20.0, 2.0), noisy());
  print(o.result);
  expect_only(o.result, "soil_layer");
  EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
}

TEST(Loop, AWeakerLayerBelowIsResidualStructureTheVocabularyDoesNotExplain) {
  // Loose soil below 17 cm (x0.6): no soil the vocabulary knows (a layer is stronger or
  // denser below). The loop must not name soil_layer with a ratio below 1, nor any effect in
  // its place, and must give the residual table.
  const auto o = run(five_depths(), layered(17.0, 0.6), noisy());
  print(o.result);
  EXPECT_TRUE(o.result.effects.empty());
  ASSERT_TRUE(o.result.unexplained);
  const auto& u = *o.result.unexplained;
  EXPECT_NE(u.reason.find("not explained by the vocabulary"), std::string::npos) << u.reason;
  EXPECT_EQ(u.closest_effect, "soil_layer");
  EXPECT_NE(u.needs.find("strength_ratio"), std::string::npos) << u.needs;
  // What it would need is the truth's ratio (within 3 se), outside the plausible [1, 5].
  for (const auto& p : u.parameters)
    if (p.name == "strength_ratio") {
      EXPECT_LT(p.value, 1.0);
      EXPECT_NEAR(p.value, 0.6, 3 * p.standard_error);
    }
  // One cell per treatment (2 speeds x 4 rakes x 5 depths), each over the 4 blocks.
  ASSERT_EQ(u.residuals.size(), 40u);
  EXPECT_EQ(u.residuals.front().runs, 4u);
  // The deep cells carry the structure: measured below the calibrated model at 40 cm on average
  // (the weaker soil) by more than the noise's standard error of a 4-run mean.
  double deep = 0.0;
  int n_deep = 0;
  for (const auto& c : u.residuals)
    if (c.depth_cm == 40) deep += c.mean_kN_per_cm, ++n_deep;
  EXPECT_LT(deep / n_deep, -kSigma / 2) << deep / n_deep;
}

// effect_names() is what `loop --effects` accepts and its help lists: the library's own names, in
// its order (a name listed and not built, or built and not listed, fails here).
TEST(Loop, TheEffectNamesAreTheLibrarysInItsOrder) {
  const auto data = stats::parse_measured(testing::measured_csv(five_depths(), [](const DesignRun&) { return 0.5; }, {}), "b.csv");
  const auto baseline = model_baseline(std::make_shared<testing::WedgeTestModel>(), declared_soil(), data);
  std::vector<std::string> built;
  for (const auto& e : effect_library(data, *baseline)) built.push_back(e->name());
  EXPECT_EQ(built, effect_names());
}

TEST(Loop, EachEffectDeclaresTheRangesASoilOrInstrumentCanHave) {
  auto design = five_depths();
  for (auto& r : design) r.attained_depth_cm = r.treatment.depth_cm - 2;
  const auto data = stats::parse_measured(testing::measured_csv(design, [](const DesignRun&) { return 0.5; }, {}), "b.csv");
  auto m = std::make_shared<testing::WedgeTestModel>();
  const auto baseline = model_baseline(m, declared_soil(), data);
  std::map<std::string, const Effect*> by_name;
  const auto library = effect_library(data, *baseline);
  for (const auto& e : library) by_name[e->name()] = e.get();
  auto spec = [&](const std::string& effect, const std::string& parameter) -> const ParameterSpec& {
    for (const auto& s : by_name.at(effect)->parameters())
      if (s.name == parameter) return s;
    throw std::out_of_range(parameter);
  };
  // An attained depth not deeper than nominal, and not shallower than measured: 0 <= f <= 1.
  EXPECT_EQ(spec("attained_depth", "shortfall_fraction").lower, 0.0);
  EXPECT_EQ(spec("attained_depth", "shortfall_fraction").upper, 1.0);
  // A layer inside the tested depths (10-40 cm), stronger below: ratio >= 1.
  EXPECT_EQ(spec("soil_layer", "depth_cm").lower, 10.0);
  EXPECT_EQ(spec("soil_layer", "depth_cm").upper, 40.0);
  EXPECT_EQ(spec("soil_layer", "strength_ratio").lower, 1.0);
  EXPECT_TRUE(spec("soil_layer", "strength_ratio").has_wide_range());  // so a weaker one is told
  // Adhesion and inertia pull against the travel: >= 0.
  EXPECT_EQ(spec("tool_adhesion", "adhesion_kPa").lower, 0.0);
  EXPECT_EQ(spec("speed_inertia", "inertia_factor").lower, 0.0);
  // The field gradient keeps every position's strength positive (1 + g x >= 0.25 over the
  // positions: position_m 10-40 m, centred, |x| <= 15 m).
  const auto& g = spec("spatial_strength", "gradient_per_m");
  EXPECT_NEAR(g.upper * 15, 0.75, 1e-12);
  EXPECT_NEAR(g.lower * 15, -0.75, 1e-12);
  // Every start of the plausible fit lies inside its range.
  for (const auto& e : library)
    for (const auto& s : e->parameters()) {
      EXPECT_TRUE(s.plausible(s.initial)) << e->name() << "." << s.name;
      for (double v : s.other_starts) EXPECT_TRUE(s.plausible(v)) << e->name() << "." << s.name;
    }
}

TEST(Loop, FindsASpatialStrengthGradientAtTwoSizes) {
  // Strength rising 6% and 15% per block along the field (position_m = 10 m per block).
  for (double per_block : {0.06, 0.15}) {
    const auto o = run(five_depths(), [per_block](const DesignRun& r) {
      return testing::specific(model, r.treatment, testing::scaled(field_soil(), 1.0 + per_block * (r.treatment.block - 2.5)));
    }, noisy());
    print(o.result);
    expect_only(o.result, "spatial_strength");
    expect_within_uncertainty(o.result, "gradient_per_m", per_block / 10.0);
    EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
  }
}

TEST(Loop, FindsToolAdhesionAtTwoSizes) {
  for (double adhesion_kPa : {40.0, 80.0}) {
    const auto o = run(five_depths(), [adhesion_kPa](const DesignRun& r) {
      Soil s = field_soil();
      s.adhesion_kPa = adhesion_kPa;
      return testing::specific(model, r.treatment, s);
    }, noisy());
    print(o.result);
    expect_only(o.result, "tool_adhesion");
    expect_within_uncertainty(o.result, "adhesion_kPa", adhesion_kPa);
    EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
  }
}

TEST(Loop, FindsSpeedInertiaAtTwoSizesWithThreeSpeeds) {
  testing::Design d;
  d.speeds_kph = {2, 4, 6};
  d.depths_cm = {15, 25, 40};
  for (double factor : {10.0, 30.0}) {
    const auto o = run(testing::make_design(d), [factor](const DesignRun& r) {
      const double v = units::kph_to_m_per_s(r.treatment.speed_kph);
      // f rho v^2 d per unit width, N/m -> kN/cm (effect.hpp).
      return testing::specific(model, r.treatment, field_soil()) +
             factor * field_soil().bulk_density_kg_per_m3 * v * v * r.treatment.depth_cm / 100.0 / 1.0e5;
    }, noisy());
    print(o.result);
    expect_only(o.result, "speed_inertia");
    expect_within_uncertainty(o.result, "inertia_factor", factor);
    EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
  }
}

TEST(Loop, FindsInstrumentDriftAtTwoSizes) {
  for (double per_run : {0.0008, 0.002}) {
    const auto o = run(five_depths(), [per_run](const DesignRun& r) {
      return testing::specific(model, r.treatment, field_soil()) + per_run * (r.run_order - 1);
    }, noisy());
    print(o.result);
    expect_only(o.result, "instrument_drift");
    expect_within_uncertainty(o.result, "drift_kN_per_cm_per_run", per_run);
    EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
  }
}

TEST(Loop, FindsADriftZeroedEachDayAtTwoSizes) {
  // Four days, one block each, a run every 6 min from 08:00 (40 runs, 3.9 h): the instrument
  // is zeroed each morning and drifts linearly through the day. The loop is told only the
  // start times; the whole-campaign drift must not take it.
  for (double per_hour : {0.02, 0.05}) {
    auto design = five_depths();
    testing::one_block_a_day(design);
    const auto o = run(design, [per_hour](const DesignRun& r) {
      return testing::specific(model, r.treatment, field_soil()) + per_hour * r.hours_into_session;
    }, noisy());
    print(o.result);
    expect_only(o.result, "session_drift");
    expect_within_uncertainty(o.result, "drift_kN_per_cm_per_hour", per_hour);
    expect_within_uncertainty(o.result, "curvature_kN_per_cm_per_hour2", 0.0);
    EXPECT_LT(o.result.after.metrics.cv_rmse, 0.7 * o.result.calibrated->metrics.cv_rmse);
  }
}

TEST(Loop, ADeclaredSessionColumnSetsWhereTheDriftRestarts) {
  // Two sessions a day (the logger restarted at noon): a `session` column says so, and the
  // drift restarts at each session's first run, not at each date.
  auto design = five_depths();
  testing::one_block_a_day(design, 10.0);  // 40 runs from 08:00 to 14:30
  std::string csv;
  const auto base = testing::measured_csv(design, [](const DesignRun& r) {
    const double into = r.hours_into_session >= 4.0 ? r.hours_into_session - 4.0 : r.hours_into_session;
    return testing::specific(model, r.treatment, field_soil()) + 0.04 * into;
  }, noisy());
  // Append the session column: block (the day) and morning or afternoon.
  std::size_t at = 0, line = 0;
  while (at < base.size()) {
    const auto end = base.find('\n', at);
    std::string row = base.substr(at, end - at);
    if (line == 0) row += ",session";
    else row += "," + std::to_string(design[line - 1].treatment.block) + (design[line - 1].hours_into_session >= 4.0 ? "pm" : "am");
    csv += row + "\n";
    at = end + 1;
    ++line;
  }
  const auto data = stats::parse_measured(csv, "sessions.csv");
  EXPECT_EQ(data.session_source, "session column");
  auto m = std::make_shared<testing::WedgeTestModel>();
  const auto result = run_loop(data, *model_baseline(m, declared_soil(), data));
  print(result);
  expect_only(result, "session_drift");
  expect_within_uncertainty(result, "drift_kN_per_cm_per_hour", 0.04);
}

TEST(Loop, PureNoiseOverSeveralDaysAddsNothing) {
  auto design = five_depths();
  testing::one_block_a_day(design);
  const auto o = run(design, [](const DesignRun& r) { return testing::specific(model, r.treatment, field_soil()); }, noisy());
  print(o.result);
  EXPECT_TRUE(o.result.effects.empty());
  EXPECT_FALSE(o.result.unexplained);
  bool tried = false;
  for (const auto& x : o.result.rejected)
    if (x.name == "session_drift") tried = x.reason.find("does not pay") != std::string::npos;
  EXPECT_TRUE(tried);  // it was fitted, and did not pay
}

// The Wald criterion off: in this design the gradient's own standard error is large (about
// 1.1 se from no effect), so with the defaults the loop keeps the drift (the truth) alone;
// here the test is of the confounding check itself.
LoopOptions confounding_options() {
  LoopOptions o;
  o.min_wald_z = 0.0;
  return o;
}

TEST(Loop, ReportsDriftAndFieldGradientAsConfoundedWhenBlocksRunInOrderOnNearlyEqualDrafts) {
  // One depth, one rake, five speeds: every draft nearly alike, so a strength gradient across
  // the blocks (a multiplier) and a drift in run order (an offset) with the blocks run one
  // after the other change the prediction in the same way.
  testing::Design d;
  d.speeds_kph = {3, 3.5, 4, 4.5, 5};
  d.rakes_deg = {45, 50};
  d.depths_cm = {25};
  const auto o = run(testing::make_design(d), [](const DesignRun& r) {
    return testing::specific(model, r.treatment, field_soil()) + 0.003 * (r.run_order - 1);
  }, noisy(), confounding_options());
  print(o.result);
  EXPECT_TRUE(o.result.effects.empty());
  ASSERT_EQ(o.result.confounded.size(), 1u);
  const auto& group = o.result.confounded[0];
  EXPECT_NE(std::find(group.begin(), group.end(), "instrument_drift"), group.end());
  EXPECT_NE(std::find(group.begin(), group.end(), "spatial_strength"), group.end());
}

TEST(Loop, OneStepCrossValidationAgreesWithExactRefits) {
  // The default cross-validation takes one Gauss-Newton step per fold instead of refitting;
  // on a nonlinear effect (a layer's depth) it must give nearly the refits' error.
  const auto truth = [](const DesignRun& r) {
    const Soil s = field_soil(), k = testing::scaled(s, 1.4);
    const double z = 22.0;
    if (r.treatment.depth_cm <= z) return testing::specific(model, r.treatment, s);
    return testing::specific(model, r.treatment, s, z) + testing::specific(model, r.treatment, k) -
           testing::specific(model, r.treatment, k, z);
  };
  LoopOptions exact;
  exact.exact_cv = true;
  const auto a = run(five_depths(), truth, noisy());
  const auto b = run(five_depths(), truth, noisy(), exact);
  ASSERT_EQ(a.result.effects.size(), b.result.effects.size());
  EXPECT_NEAR(a.result.after.metrics.cv_rmse, b.result.after.metrics.cv_rmse, 0.05 * b.result.after.metrics.cv_rmse);
  EXPECT_NEAR(a.result.calibrated->metrics.cv_rmse, b.result.calibrated->metrics.cv_rmse,
              0.05 * b.result.calibrated->metrics.cv_rmse);
}

TEST(Loop, KFoldWithoutBlocks) {
  // One block: no leave-one-block-out; k-fold by run index instead.
  testing::Design d;
  d.blocks = {1};
  d.speeds_kph = {3, 4, 5};
  const auto o = run(testing::make_design(d), [](const DesignRun& r) {
    Soil s = field_soil();
    s.adhesion_kPa = 60.0;
    return testing::specific(model, r.treatment, s);
  }, noisy());
  print(o.result);
  EXPECT_EQ(o.result.cross_validation.rfind("8-fold", 0), 0u);
  expect_only(o.result, "tool_adhesion");
  expect_within_uncertainty(o.result, "adhesion_kPa", 60.0);
}

}  // namespace
// The power table (bench/loop/power.sh runs it; not part of the suite): for each effect, the
// smallest size the loop names alone in all three noise draws (sigma 0.02 kN/cm, two 8 sigma
// outliers, the 160-run five-depth design), with the effect's RMS share of the prediction.
TEST(LoopPower, DISABLED_SmallestEffectFoundAtAGivenNoise) {
  struct Kind {
    std::string effect;
    std::vector<double> sizes;
    std::function<double(const DesignRun&, double)> truth;
    bool days = false;
  };
  auto base = [](const DesignRun& r) { return testing::specific(model, r.treatment, field_soil()); };
  const std::vector<Kind> kinds = {
      {"attained_depth", {0.1, 0.25, 0.5, 1.0, 2.0},
       [](const DesignRun& r, double) { return testing::specific(model, r.treatment, field_soil(), r.attained_depth_cm); }},
      {"soil_layer", {1.01, 1.02, 1.05, 1.1}, [](const DesignRun& r, double k) { return layered(25.0, k)(r); }},
      {"spatial_strength", {0.0025, 0.005, 0.01, 0.02},
       [](const DesignRun& r, double g) {
         return testing::specific(model, r.treatment, testing::scaled(field_soil(), 1.0 + g * (r.treatment.block - 2.5)));
       }},
      {"tool_adhesion", {5.0, 10.0, 15.0, 20.0},
       [](const DesignRun& r, double a) {
         Soil s = field_soil();
         s.adhesion_kPa = a;
         return testing::specific(model, r.treatment, s);
       }},
      {"instrument_drift", {0.00005, 0.0001, 0.0002, 0.0004},
       [base](const DesignRun& r, double k) { return base(r) + k * (r.run_order - 1); }},
      {"session_drift", {0.005, 0.0075, 0.01, 0.02},
       [base](const DesignRun& r, double k) { return base(r) + k * r.hours_into_session; }, true},
  };
  std::printf("effect,size,found_of_3,rms_effect_kN_per_cm,rms_over_sigma\n");
  for (const auto& kind : kinds)
    for (double size : kind.sizes) {
      auto design = five_depths();
      if (kind.effect == "attained_depth")
        for (auto& r : design)
          if (r.treatment.rake_deg >= 60 && r.treatment.depth_cm >= 20) r.attained_depth_cm = r.treatment.depth_cm - size;
      if (kind.days) testing::one_block_a_day(design);
      double ss = 0.0;
      for (const auto& r : design) ss += std::pow(kind.truth(r, size) - base(r), 2);
      const double rms = std::sqrt(ss / static_cast<double>(design.size()));
      int found = 0;
      for (unsigned seed : {7u, 8u, 9u}) {
        auto noise = noisy();
        noise.seed = seed;
        const auto o = run(design, [&](const DesignRun& r) { return kind.truth(r, size); }, noise);
        found += o.result.effects.size() == 1 && o.result.effects[0].name == kind.effect;
      }
      std::printf("%s,%g,%d,%.4f,%.2f\n", kind.effect.c_str(), size, found, rms, rms / kSigma);
      std::fflush(stdout);
    }
}

}  // namespace draftlab::loop

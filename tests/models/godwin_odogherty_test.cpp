#include "draftlab/models/godwin_odogherty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace draftlab;
using namespace draftlab::models;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ToolCase tool(double rake_deg, double depth_m, double speed_m_per_s, double width_m = 0.05) {
  return {depth_m, width_m, rake_deg * kDeg, speed_m_per_s};
}

SoilSI thesis_soil() { return soil_si(Soil{}); }

}  // namespace

TEST(BrinchHansen, FrictionlessDeepFactorIsPrandtlTimesTheDepthFactor) {
  // Source: Brinch Hansen (1961): K_c = N_c (1.58 + 4.09 tan^4 phi), N_c(0) = pi + 2 (Prandtl);
  // so K_c = 1.58 (pi + 2) = 8.1237 and K_q = 0 without friction.
  const auto f = brinch_hansen_deep_factors(0.0);
  EXPECT_NEAR(f.k_c, 1.58 * (std::numbers::pi + 2.0), 1e-12);
  EXPECT_DOUBLE_EQ(f.k_q, 0.0);
  // and N_c(phi) tends to pi + 2 from above as phi -> 0 (continuity of the two branches)
  EXPECT_NEAR(brinch_hansen_deep_factors(1e-6).k_c, f.k_c, 1e-4);
}

TEST(GodwinOdogherty, InertiaTermVanishesAtZeroSpeedAndGrowsAsTheSquare) {
  // Source: the inertia term rho v^2 N_i d (w + 0.6 d) sin(alpha + delta) (Godwin and O'Dogherty 2007).
  const auto soil = thesis_soil();
  const auto at_rest = godwin_odogherty(tool(45, 0.1, 0.0), soil);
  EXPECT_DOUBLE_EQ(at_rest.inertia_draft_N, 0.0);
  const auto slow = godwin_odogherty(tool(45, 0.1, 1.0), soil);
  const auto fast = godwin_odogherty(tool(45, 0.1, 2.0), soil);
  EXPECT_GT(slow.inertia_draft_N, 0.0);
  EXPECT_NEAR(fast.inertia_draft_N, 4.0 * slow.inertia_draft_N, 1e-12 * fast.inertia_draft_N);
  EXPECT_NEAR(slow.draft_N - at_rest.draft_N, slow.inertia_draft_N, 1e-9);
  // and the static parts do not depend on speed
  EXPECT_DOUBLE_EQ(slow.crescent_draft_N, at_rest.crescent_draft_N);
  EXPECT_DOUBLE_EQ(slow.critical_depth_m, at_rest.critical_depth_m);
}

TEST(GodwinOdogherty, InertiaFactorIsMcKyesExpression) {
  // Source: N_i = [tan b + cot(b+p)] / {[cos(a+d) + sin(a+d) cot(b+p)] (1 + tan b cot a)} (McKyes 1985,
  // on Godwin and O'Dogherty's slide), evaluated here by hand at the reported beta.
  const auto soil = thesis_soil();
  const auto g = godwin_odogherty(tool(60, 0.1, 1.0), soil);
  const double a = 60 * kDeg, b = g.factors.beta_rad, p = soil.phi_rad, dl = soil.delta_rad;
  const double cot_bp = 1.0 / std::tan(b + p);
  const double expected = (std::tan(b) + cot_bp) / ((std::cos(a + dl) + std::sin(a + dl) * cot_bp) *
                                                    (1.0 + std::tan(b) / std::tan(a)));
  EXPECT_NEAR(g.inertia_factor, expected, 1e-12);
}

TEST(GodwinOdogherty, CrescentAboveTheCriticalDepthUsesTheEffectiveWidth) {
  // Source: H = (gamma d^2 N_gamma + c d N_c + ca d N_a + q d N_q) {w + d [m - (m-1)/3]} sin(a+d)
  // (Godwin and O'Dogherty 2007), at a depth above d_c.
  const auto soil = thesis_soil();
  const auto probe = godwin_odogherty(tool(45, 0.3, 0.0), soil);
  const double d = 0.5 * probe.critical_depth_m;
  const auto g = godwin_odogherty(tool(45, d, 0.0), soil);
  const double m = g.rupture_ratio;
  EXPECT_NEAR(m, 1.0 / std::tan(45 * kDeg) + 1.0 / std::tan(g.factors.beta_rad), 1e-12);
  const double w_eff = 0.05 + d * (m - (m - 1.0) / 3.0);
  EXPECT_NEAR(g.effective_width_m, w_eff, 1e-12);
  const double expected =
      (soil.unit_weight_N_per_m3 * d * d * g.factors.n_gamma + soil.cohesion_Pa * d * g.factors.n_c) * w_eff *
      std::sin(45 * kDeg + soil.delta_rad);
  EXPECT_NEAR(g.draft_N, expected, 1e-9 * expected);
  EXPECT_DOUBLE_EQ(g.lateral_draft_N, 0.0);
}

TEST(GodwinOdogherty, AtTheCriticalDepthBothFailureModesCostTheSameForMoreDepth) {
  // Source: the definition of d_c used here: d/dd of the crescent force equals the lateral force
  // per unit depth w [K_q gamma d + K_c c] (checked with a central difference).
  const auto soil = thesis_soil();
  for (double a : {30.0, 45.0, 60.0, 75.0}) {
    const auto g = godwin_odogherty(tool(a, 0.3, 0.0), soil);
    const double dc = g.critical_depth_m;
    ASSERT_GT(dc, 0.0);
    const double h = 1e-6;
    auto crescent_only = [&](double d) { return godwin_odogherty(tool(a, d, 0.0), soil, 10.0).draft_N; };
    const double slope = (crescent_only(dc + h) - crescent_only(dc - h)) / (2 * h);
    const double lateral =
        0.05 * (g.lateral.k_q * soil.unit_weight_N_per_m3 * dc + g.lateral.k_c * soil.cohesion_Pa);
    EXPECT_NEAR(slope, lateral, 1e-4 * lateral) << a;
  }
}

TEST(GodwinOdogherty, BelowTheCriticalDepthTheLateralForceIsIntegrated) {
  // Source: integral from d_c to d of w [K_q (gamma z + q) + K_c c] dz, and continuity at d_c.
  const auto soil = thesis_soil();
  const auto deep = godwin_odogherty(tool(60, 0.4, 1.0), soil, 0.2);
  const double w = 0.05;
  const double expected = w * (deep.lateral.k_q * soil.unit_weight_N_per_m3 * (0.16 - 0.04) / 2.0 +
                               deep.lateral.k_c * soil.cohesion_Pa * 0.2);
  EXPECT_NEAR(deep.lateral_draft_N, expected, 1e-9 * expected);
  const auto at = godwin_odogherty(tool(60, 0.2, 1.0), soil, 0.2);
  EXPECT_NEAR(deep.crescent_draft_N + deep.inertia_draft_N, at.draft_N, 1e-9);
  const auto just_below = godwin_odogherty(tool(60, 0.2 + 1e-9, 1.0), soil, 0.2);
  EXPECT_NEAR(just_below.draft_N, at.draft_N, 1e-4);
}

TEST(GodwinOdogherty, CriticalDepthCanBeFixedFromTheSoil) {
  // Source: the thesis's observed critical depth, 34 cm (5.5/6), given as extra.critical_depth_cm.
  Soil soil;
  soil.extra["critical_depth_cm"] = 34.0;
  Treatment t;
  t.rake_deg = 45;
  t.depth_cm = 25;
  t.speed_kph = 3;
  const auto p = godwin_odogherty_prediction(t, soil);
  EXPECT_DOUBLE_EQ(p.details.at("critical_depth_cm"), 34.0);
  EXPECT_DOUBLE_EQ(p.details.at("lateral_kN"), 0.0);
}

TEST(GodwinOdogherty, DraftRisesWithDepth) {
  // Source: both failure modes need more force for more depth (positive terms in d and d^2).
  const auto soil = thesis_soil();
  for (double a : {30.0, 45.0, 60.0, 75.0, 90.0}) {
    double previous = 0.0;
    for (double d = 0.05; d <= 0.6; d += 0.05) {
      const double draft = godwin_odogherty(tool(a, d, 1.1), soil).draft_N;
      EXPECT_GT(draft, previous) << a << " " << d;
      previous = draft;
    }
  }
}

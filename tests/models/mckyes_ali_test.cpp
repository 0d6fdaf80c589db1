#include "draftlab/models/mckyes_ali.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "draftlab/core/units.hpp"

using namespace draftlab;
using namespace draftlab::models;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The 2D wedge solved from its two equilibrium equations (McKyes 1985 ch. 4 free body):
// P sin(a+d) - R sin(b+p) = c d cot b - ca d cot a,
// P cos(a+d) + R cos(b+p) = W + c d + ca d + q d (cot a + cot b), W = gamma d^2 (cot a + cot b)/2.
double equilibrium_force(double a, double dl, double p, double b, double gamma, double c, double ca, double q,
                         double d) {
  const double cot_a = 1.0 / std::tan(a);
  const double cot_b = 1.0 / std::tan(b);
  const double w = 0.5 * gamma * d * d * (cot_a + cot_b);
  const double r1 = c * d * cot_b - ca * d * cot_a;
  const double r2 = w + c * d + ca * d + q * d * (cot_a + cot_b);
  const double a11 = std::sin(a + dl), a12 = -std::sin(b + p), a21 = std::cos(a + dl), a22 = std::cos(b + p);
  return (r1 * a22 - a12 * r2) / (a11 * a22 - a12 * a21);
}

Treatment tine(double rake_deg, double depth_cm, double speed_kph = 3.0, double width_cm = 5.0) {
  Treatment t;
  t.rake_deg = rake_deg;
  t.depth_cm = depth_cm;
  t.speed_kph = speed_kph;
  t.width_cm = width_cm;
  return t;
}

}  // namespace

TEST(Wedge2D, FactorsSolveTheWedgeEquilibrium) {
  // Source: statics of the wedge (equilibrium_force above), for several geometries.
  for (double a : {30.0, 45.0, 60.0, 75.0, 90.0})
    for (double b : {20.0, 35.0, 50.0})
      for (double p : {0.0, 10.0, 30.0}) {
        const double dl = 2.0 * p / 3.0;
        const auto f = wedge_factors_2d(a * kDeg, dl * kDeg, p * kDeg, b * kDeg);
        const double gamma = 15e3, c = 7e3, ca = 2e3, q = 1.5e3, d = 0.3;
        const double from_factors =
            gamma * d * d * f.n_gamma + c * d * f.n_c + q * d * f.n_q + ca * d * f.n_a;
        EXPECT_NEAR(from_factors,
                    equilibrium_force(a * kDeg, dl * kDeg, p * kDeg, b * kDeg, gamma, c, ca, q, d),
                    1e-9 * std::abs(from_factors))
            << a << " " << b << " " << p;
      }
}

TEST(Wedge2D, WorkedExampleMatchesTheReferenceScript) {
  // Source: tests/models/reference/analytical_reference.R (grid search on the equilibrium force):
  // alpha 60, delta 20, phi 35 deg, d 0.5 m, w 1 m, rho 1800 kg/m3, g 9.81, c = ca = q = 0:
  // beta* = 28.104 deg, N_gamma = 1.819615, P = 8032.69 N, H = 7910.66 N.
  const double a = 60 * kDeg, dl = 20 * kDeg, p = 35 * kDeg;
  const auto [lo, hi] = admissible_beta(a, dl, p);
  const double beta = minimise_on([&](double b) { return wedge_factors_2d(a, dl, p, b).n_gamma; }, lo, hi);
  const auto f = wedge_factors_2d(a, dl, p, beta);
  EXPECT_NEAR(beta / kDeg, 28.104, 0.01);
  EXPECT_NEAR(f.n_gamma, 1.819615, 1e-5);
  const double force = 1800 * 9.81 * 0.25 * f.n_gamma;
  EXPECT_NEAR(force, 8032.69, 0.05);
  EXPECT_NEAR(force * std::sin(a + dl), 7910.66, 0.05);
}

TEST(McKyesAli, ReducesToTheTwoDimensionalFactorsAsTheWidthGrows) {
  // Source: McKyes and Ali's crescent terms are (r/w) sin(rho); they vanish as w -> infinity.
  for (double a : {30.0, 60.0, 90.0})
    for (double b : {25.0, 45.0}) {
      const auto f2 = wedge_factors_2d(a * kDeg, 7 * kDeg, 10 * kDeg, b * kDeg);
      const auto f3 = mckyes_ali_factors(a * kDeg, 7 * kDeg, 10 * kDeg, b * kDeg, 0.3, 1e7);
      EXPECT_NEAR(f3.n_gamma, f2.n_gamma, 1e-6 * f2.n_gamma);
      EXPECT_NEAR(f3.n_c, f2.n_c, 1e-6 * std::abs(f2.n_c));
      EXPECT_NEAR(f3.n_q, f2.n_q, 1e-6 * f2.n_q);
      EXPECT_NEAR(f3.n_a, f2.n_a, 1e-12 + 1e-6 * std::abs(f2.n_a));
      // and a narrow tool needs more than the 2D wedge of the same width
      const auto narrow = mckyes_ali_factors(a * kDeg, 7 * kDeg, 10 * kDeg, b * kDeg, 0.3, 0.05);
      EXPECT_GT(narrow.n_gamma, f2.n_gamma);
    }
}

TEST(McKyesAli, VerticalToolHasQuarterCircleCrescents) {
  // Source: geometry; with alpha = 90 deg the tool top is above the tip, so rho = 90 deg and
  // the crescent reaches r = d cot(beta) sideways.
  const auto f = mckyes_ali_factors(90 * kDeg, 5 * kDeg, 10 * kDeg, 40 * kDeg, 0.2, 0.05);
  EXPECT_NEAR(f.crescent_angle_rad / kDeg, 90.0, 1e-9);
  EXPECT_NEAR(f.rupture_distance_m, 0.2 / std::tan(40 * kDeg), 1e-12);
}

TEST(McKyesAli, ThesisSoilCaseMatchesTheReferenceScript) {
  // Source: tests/models/reference/analytical_reference.R: thesis soil (Table 5.1; delta = 2/3 phi,
  // ca = 0), alpha 75 deg, d 0.25 m, w 0.05 m: beta* 70.316 deg, N_gamma 2.87612, N_c 12.94128,
  // N_q 7.63133, N_a 3.04126, rho 64.644 deg, draft 0.595510 kN; minimising the total force:
  // beta* 62.790 deg, draft 0.565181 kN.
  const auto p = mckyes_ali_prediction(tine(75, 25), Soil{}, FailureSearch::kMinimiseWeightFactor);
  EXPECT_NEAR(p.details.at("failure_angle_deg"), 70.316, 0.01);
  EXPECT_NEAR(p.details.at("N_gamma"), 2.87612, 1e-4);
  EXPECT_NEAR(p.details.at("N_c"), 12.94128, 2e-3);
  EXPECT_NEAR(p.details.at("N_q"), 7.63133, 2e-3);
  EXPECT_NEAR(p.details.at("N_a"), 3.04126, 2e-3);
  EXPECT_NEAR(p.details.at("crescent_angle_deg"), 64.644, 0.01);
  EXPECT_NEAR(p.draft_kN, 0.595510, 2e-5);
  const auto q = mckyes_ali_prediction(tine(75, 25), Soil{}, FailureSearch::kMinimiseTotalForce);
  EXPECT_NEAR(q.details.at("failure_angle_deg"), 62.790, 0.01);
  EXPECT_NEAR(q.draft_kN, 0.565181, 2e-6);
}

TEST(McKyesAli, MinimisingTheTotalForceNeverGivesMoreDraft) {
  // Source: Perumpral et al. take the minimum of the force over beta, McKyes the force at one beta.
  for (double a : {30.0, 45.0, 60.0, 75.0})
    for (double d : {15.0, 25.0, 40.0}) {
      const auto m = mckyes_ali_prediction(tine(a, d), Soil{}, FailureSearch::kMinimiseWeightFactor);
      const auto p = mckyes_ali_prediction(tine(a, d), Soil{}, FailureSearch::kMinimiseTotalForce);
      EXPECT_LE(p.draft_kN, m.draft_kN * (1 + 1e-9)) << a << " " << d;
    }
}

TEST(McKyesAli, WithoutCohesionAdhesionOrSurchargeOnlyTheWeightTermIsLeft) {
  // Source: P = w (gamma d^2 N_gamma + ...) with c = ca = q = 0 is w gamma d^2 N_gamma, so the
  // draft is that times sin(alpha + delta) and proportional to the unit weight.
  Soil soil;
  soil.cohesion_kPa = 0.0;
  soil.adhesion_kPa = 0.0;
  soil.surcharge_kPa = 0.0;
  const auto t = tine(45, 30);
  const auto p = mckyes_ali_prediction(t, soil, FailureSearch::kMinimiseWeightFactor);
  const double gamma = soil.bulk_density_kg_per_m3 * units::kStandardGravity_m_per_s2;
  const double expected_N =
      0.05 * gamma * 0.09 * p.details.at("N_gamma") * std::sin((45 + 20.0 / 3.0) * kDeg);
  EXPECT_NEAR(p.draft_kN * 1000, expected_N, 1e-9 * expected_N);
  Soil heavier = soil;
  heavier.bulk_density_kg_per_m3 *= 2.0;
  EXPECT_NEAR(mckyes_ali_prediction(t, heavier, FailureSearch::kMinimiseWeightFactor).draft_kN,
              2.0 * p.draft_kN, 1e-12);
}

TEST(McKyesAli, DraftRisesWithDepth) {
  // Source: every term of P grows with d (d and d^2 times positive factors).
  for (auto search : {FailureSearch::kMinimiseWeightFactor, FailureSearch::kMinimiseTotalForce})
    for (double a : {30.0, 45.0, 60.0, 75.0, 90.0}) {
      double previous = 0.0;
      for (double d = 5.0; d <= 60.0; d += 5.0) {
        const double draft = mckyes_ali_prediction(tine(a, d), Soil{}, search).draft_kN;
        EXPECT_GT(draft, previous) << a << " " << d;
        previous = draft;
      }
    }
}

TEST(McKyesAli, UsesTheAttainedDepthWhenKnown) {
  // Source: Treatment::working_depth_cm; the thesis's 60 deg tine reached 20 of 25 cm (Table 5.16).
  auto nominal = tine(60, 25);
  auto attained = nominal;
  attained.attained_depth_cm = 20.0;
  EXPECT_DOUBLE_EQ(
      mckyes_ali_prediction(attained, Soil{}, FailureSearch::kMinimiseWeightFactor).draft_kN,
      mckyes_ali_prediction(tine(60, 20), Soil{}, FailureSearch::kMinimiseWeightFactor).draft_kN);
}

TEST(McKyesAli, ReportedFailureAngleMinimisesTheWeightFactor) {
  // Source: McKyes' rule; N_gamma one degree either side (within the admissible range) is larger.
  const auto t = tine(60, 30);
  const auto p = mckyes_ali_prediction(t, Soil{}, FailureSearch::kMinimiseWeightFactor);
  const double beta = p.details.at("failure_angle_deg") * kDeg;
  const double phi = 10 * kDeg, dl = 20.0 / 3.0 * kDeg;
  for (double step : {-1.0, 1.0}) {
    const double b = beta + step * kDeg;
    if (b <= 0 || b >= admissible_beta(60 * kDeg, dl, phi).second) continue;
    EXPECT_GT(mckyes_ali_factors(60 * kDeg, dl, phi, b, 0.3, 0.05).n_gamma, p.details.at("N_gamma"));
  }
}

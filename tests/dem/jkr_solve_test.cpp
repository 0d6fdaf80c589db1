// The JKR contact radius the force loop uses (contact::jkr_state: a tabulated start and one Halley
// step) against a tight reference solve of the relation as the header writes it (Johnson, Kendall &
// Roberts 1971, gamma normalised to EDEM's stated pull-off):
//   delta(a) = a^2 / R* - sqrt(2 pi gamma a / E*),   F(a) = 4 E* a^3 / (3 R*) - sqrt(8 pi gamma E*) a^3/2
// over the whole stable branch, from the critical (pull-off side) overlap up to 30 % of R*.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "draftlab/dem/contact/normal/jkr.hpp"
#include "draftlab/dem/material.hpp"

namespace draftlab::dem {
namespace {

using contact::jkr_critical_overlap;
using contact::jkr_force;
using contact::jkr_overlap;
using contact::jkr_state;

struct Case {
  const char* name;
  double E_eff, r_eff, gamma;
};

// The `check` soil (G 1e7 Pa, nu 0.25: E* = 1.333e7 Pa) with gamma 5 J/m2 scaled by (R / 4 mm)^2
// (dem/scenario soil_interaction): a 6 mm pair, a 12.5 mm sphere on a wall, the thesis's 4 mm pair
// at a weak surface energy (where t = delta / D is large: the series branch), and the tool
// adhesion's 381 J/m2 on steel (docs/studies/2026-12-22-dem-cost.md).
const Case kCases[] = {
    {"check pair", 1.3333e7, 0.003, 11.25},
    {"check wall", 2.6666e7, 0.0125, 48.83},
    {"weak gamma", 1.3333e7, 0.002, 1e-3},
    {"tool adhesion", 2.6666e7, 0.00625, 381.0},
};

// Bisection in long double on delta(a) - delta, increasing for a > a_c, until the bracket stops
// shrinking (relative width about 1e-19, far below the tolerances below).
long double reference_radius(const Case& k, long double delta) {
  const long double pi = std::numbers::pi_v<long double>;
  const long double E = k.E_eff, R = k.r_eff, g = k.gamma;
  auto f = [&](long double a) { return a * a / R - std::sqrt(2 * pi * g * a / E) - delta; };
  long double lo = std::cbrt(pi * g * R * R / (8 * E)), hi = 2 * lo;
  while (f(hi) < 0) hi *= 2;
  for (int i = 0; i < 400; ++i) {
    const long double mid = (lo + hi) / 2;
    if (mid <= lo || mid >= hi) break;
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

long double reference_force(const Case& k, long double a) {
  const long double pi = std::numbers::pi_v<long double>;
  return 4 * k.E_eff * a * a * a / (3 * k.r_eff) - std::sqrt(8 * pi * k.gamma * k.E_eff) * a * std::sqrt(a);
}

// Overlaps from just past the critical one (relative distances 1e-12 .. 1e-1 of |delta_c|) to
// 0.3 R*, evenly and geometrically spaced.
std::vector<double> overlaps(double delta_c, double r_eff) {
  std::vector<double> d;
  for (int e = 12; e >= 1; --e) d.push_back(delta_c - delta_c * std::pow(10.0, -e));
  for (int i = 1; i <= 4000; ++i) d.push_back(delta_c + (0.05 * r_eff - delta_c) * i / 4000.0);
  for (double x = 0.05 * r_eff; x < 0.3 * r_eff; x *= 1.01) d.push_back(x);
  return d;
}

// Against the reference, per overlap: the contact radius to 1e-13 (relative) where the relation
// lets a double solve tell it, and the force to 1e-13 of the pull-off plus what that radius error
// moves it. A double solve cannot do better than the relation's own rounding: delta(a) is a
// difference of two terms, each rounded, so a is only defined within
//   |da| = 2 eps (a^2/R + sqrt(2 pi gamma a/E)) / |d delta / d a|,
// which grows without bound at the critical point (d delta / d a = 0); there the radius is held to
// the square-root bound sqrt(4 eps |terms| / |d2 delta / d a2|) instead. eps: 8 roundings.
TEST(JkrSolve, AgreesWithBisectionOverTheWholeBranch) {
  const double eps = 8 * std::numeric_limits<double>::epsilon();
  for (const Case& k : kCases) {
    SCOPED_TRACE(k.name);
    const double c = contact::jkr_overlap_coefficient(k.E_eff, k.gamma);
    const double delta_c = jkr_critical_overlap(k.E_eff, k.r_eff, k.gamma);
    const double pull_off = contact::jkr_pull_off_force(k.r_eff, k.gamma);
    double worst_a = 0, worst_f = 0;
    for (const double delta : overlaps(delta_c, k.r_eff)) {
      const contact::JkrState s = jkr_state(c, k.r_eff, k.gamma, delta);
      ASSERT_TRUE(s.holds) << "delta " << delta << " delta_c " << delta_c;
      const long double a_ref = reference_radius(k, delta);
      const double a = static_cast<double>(a_ref);
      const double terms = a * a / k.r_eff + std::sqrt(2 * std::numbers::pi * k.gamma * a / k.E_eff);
      const double slope = 2 * a / k.r_eff - 0.5 * std::sqrt(2 * std::numbers::pi * k.gamma / (k.E_eff * a));
      const double curvature =
          2 / k.r_eff + 0.25 * std::sqrt(2 * std::numbers::pi * k.gamma / k.E_eff) * std::pow(a, -1.5);
      const double conditioning = std::min(eps * terms / slope, std::sqrt(2 * eps * terms / curvature));
      const double tol_a = 1e-13 * a + conditioning;
      EXPECT_NEAR(s.a, a, tol_a) << "delta " << delta;
      const double dF_da = 4 * k.E_eff * a * a / k.r_eff -
                           1.5 * contact::jkr_attraction_coefficient(k.E_eff, k.gamma) * std::sqrt(a);
      const double f_ref = static_cast<double>(reference_force(k, a_ref));
      const double tol_f = 1e-13 * (pull_off + std::abs(s.hertz_force)) + std::abs(dF_da) * conditioning;
      EXPECT_NEAR(s.force, f_ref, tol_f) << "delta " << delta;
      EXPECT_NEAR(s.hertz_force, 4 * k.E_eff * a * a * a / (3 * k.r_eff),
                  1e-13 * std::abs(s.hertz_force) + 4 * k.E_eff * a * a / k.r_eff * conditioning);
      worst_a = std::max(worst_a, std::abs(s.a - a) / tol_a);
      worst_f = std::max(worst_f, std::abs(s.force - f_ref) / tol_f);
    }
    std::printf("[ %s ] largest error / tolerance: a %.3g, F %.3g\n", k.name, worst_a, worst_f);
  }
}

// The contact holds down to the critical overlap delta(a_c) of the header's closed form (a_c^3 =
// pi gamma R*^2 / (8 E*)) and breaks past it, within 1e-12 of delta_c (the law reaches it along
// other roundings: D t_c), and the most attractive force on the branch is the stated pull-off
// -3/2 pi gamma R*.
TEST(JkrSolve, BreaksAtTheCriticalOverlapAndPullsOffAtOnePointFivePiGammaR) {
  for (const Case& k : kCases) {
    SCOPED_TRACE(k.name);
    const double c = contact::jkr_overlap_coefficient(k.E_eff, k.gamma);
    const double delta_c = jkr_overlap(k.E_eff, k.r_eff, k.gamma,
                                       contact::jkr_critical_contact_radius(k.E_eff, k.r_eff, k.gamma));
    EXPECT_NEAR(jkr_critical_overlap(k.E_eff, k.r_eff, k.gamma), delta_c, 1e-14 * std::abs(delta_c));
    EXPECT_TRUE(jkr_state(c, k.r_eff, k.gamma, delta_c * (1 - 1e-12)).holds);
    EXPECT_FALSE(jkr_state(c, k.r_eff, k.gamma, delta_c * (1 + 1e-12)).holds);
    EXPECT_FALSE(jkr_state(c, k.r_eff, k.gamma, 2 * delta_c).holds);
    double fmin = 0;
    for (int i = 0; i <= 20000; ++i) {
      const double delta = delta_c * (1 - 2.0 * i / 20000);  // delta_c .. -delta_c
      fmin = std::min(fmin, jkr_state(c, k.r_eff, k.gamma, delta).force);
    }
    const double pull_off = contact::jkr_pull_off_force(k.r_eff, k.gamma);
    EXPECT_NEAR(-fmin, pull_off, 1e-6 * pull_off);
  }
}

// The parts the law is made of, against long-double references: the inline inverse cube root to
// 2.5e-16 (its comment's claim: a Pade step and a series step) over 30 binades, and the tabulated
// start to 5e-7 of the root of u^4 - u = t (jkr_detail's table comment), from the critical point
// (w = sqrt(t - t_c) = 1e-9) through the table's end (w = 8) into the series (w = 40).
TEST(JkrSolve, InverseCubeRootAndStartAreAsAccurateAsStated) {
  double worst_root = 0;
  for (double v = 1e-15; v < 1e-6; v *= 1.000123) {
    const long double ref = 1 / std::cbrt(static_cast<long double>(v));
    worst_root = std::max(worst_root,
                          static_cast<double>(std::abs(contact::jkr_detail::inverse_cube_root(v) / ref - 1)));
  }
  EXPECT_LT(worst_root, 2.5e-16);
  double worst_start = 0;
  const double t_c = contact::jkr_detail::kCriticalT;
  for (double w = 1e-9; w < 40; w *= 1.0003) {
    const double t = w * w + t_c;
    long double lo = contact::jkr_detail::kCriticalU, hi = 2;  // bisection, increasing for u > u_c
    while (hi * hi * hi * hi - hi < t) hi *= 2;
    for (int i = 0; i < 400; ++i) {
      const long double mid = (lo + hi) / 2;
      if (mid <= lo || mid >= hi) break;
      (mid * mid * mid * mid - mid < t ? lo : hi) = mid;
    }
    worst_start =
        std::max(worst_start, static_cast<double>(std::abs(contact::jkr_detail::initial_u(t) / lo - 1)));
  }
  EXPECT_LT(worst_start, 5e-7);
  std::printf("inverse cube root within %.3g, start within %.3g\n", worst_root, worst_start);
}

}  // namespace
}  // namespace draftlab::dem

// K-S test and the Kolmogorov distribution: analytic and constructed cases.
#include "draftlab/stats/normality.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "draftlab/core/error.hpp"

using namespace draftlab;
using namespace draftlab::stats;

TEST(Kolmogorov, CriticalValuesOfTheLimitingDistribution) {
  // P(K > z) = 2 sum (-1)^(k-1) exp(-2k^2 z^2); at z = sqrt(ln(2/alpha)/2) the first term is
  // alpha exactly, the next two are 2 exp(-8 z^2) and 2 exp(-18 z^2), the fourth is below
  // 1e-20: the classical critical values 1.2238 (10%), 1.3581 (5%), 1.6276 (1%).
  for (double alpha : {0.10, 0.05, 0.01}) {
    const double z = std::sqrt(std::log(2.0 / alpha) / 2.0);
    const double expected = alpha - 2.0 * std::exp(-8.0 * z * z) + 2.0 * std::exp(-18.0 * z * z);
    EXPECT_NEAR(kolmogorov_survival(z), expected, 1e-15) << alpha;
  }
}

TEST(Kolmogorov, BothSeriesAgreeWhereTheySwitch) {
  // The theta form (z < 1) and the alternating series (z >= 1) are the same function.
  EXPECT_NEAR(kolmogorov_survival(1.0 - 1e-12), kolmogorov_survival(1.0), 1e-11);
  // K(1) = 1 - P(K > 1) = 0.7300003... (Kolmogorov 1933 / Smirnov 1948 tables: 0.7300).
  EXPECT_NEAR(1.0 - kolmogorov_survival(1.0), 0.7300, 5e-5);
}

TEST(Kolmogorov, LimitsAndMonotone) {
  EXPECT_EQ(kolmogorov_survival(0.0), 1.0);
  EXPECT_EQ(kolmogorov_survival(-1.0), 1.0);
  EXPECT_NEAR(kolmogorov_survival(0.2), 1.0, 1e-12);  // K(0.2) ~ 6e-27
  EXPECT_LT(kolmogorov_survival(5.0), 1e-20);
  double previous = 1.0;
  for (double z = 0.05; z < 3.0; z += 0.05) {
    const double p = kolmogorov_survival(z);
    EXPECT_LE(p, previous) << z;
    previous = p;
  }
}

TEST(KsNormal, SymmetricTwoPointSample) {
  // x = {-1, 1}: mean 0, sd sqrt(2); F(-1) = 1 - phi, F(1) = phi = Phi(1/sqrt 2) = 0.76025.
  // D+ = max(1/2 - F(-1), 1 - F(1)) = phi - 1/2, D- = -max(F(-1), F(1) - 1/2) = -(phi - 1/2).
  const auto r = ks_normal({1.0, -1.0});
  const double phi = 0.5 * std::erfc(-1.0 / std::sqrt(2.0) / std::sqrt(2.0));  // Phi(1/sqrt 2)
  EXPECT_DOUBLE_EQ(r.mean, 0.0);
  EXPECT_DOUBLE_EQ(r.sd, std::sqrt(2.0));
  EXPECT_NEAR(r.d_positive, phi - 0.5, 1e-15);
  EXPECT_NEAR(r.d_negative, -(phi - 0.5), 1e-15);
  EXPECT_NEAR(r.d_absolute, phi - 0.5, 1e-15);
  EXPECT_NEAR(r.z, std::sqrt(2.0) * (phi - 0.5), 1e-15);
  EXPECT_NEAR(r.p, kolmogorov_survival(r.z), 0.0);
}

TEST(KsNormal, TiesUseTheStepOfTheEmpiricalDistribution) {
  // {0, 0, 0, 1}: the ECDF jumps to 3/4 at 0. mean .25, sd .5: F(0) = Phi(-.5), F(1) = Phi(1.5).
  // D+ = max(3/4 - F(0), 1 - F(1)); D- = -max(F(0) - 0, F(1) - 3/4).
  const auto r = ks_normal({0.0, 1.0, 0.0, 0.0});
  auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  EXPECT_NEAR(r.d_positive, std::max(0.75 - Phi(-0.5), 1.0 - Phi(1.5)), 1e-15);
  EXPECT_NEAR(r.d_negative, -std::max(Phi(-0.5), Phi(1.5) - 0.75), 1e-15);
}

TEST(KsNormal, DegenerateSamplesAreErrors) {
  EXPECT_THROW(ks_normal({}), InputError);
  EXPECT_THROW(ks_normal({1.0}), InputError);
  EXPECT_THROW(ks_normal({2.0, 2.0, 2.0}), InputError);
  EXPECT_THROW(ks_normal({1.0, NAN}), InputError);
}

TEST(KsNormal, ByGroupSkipsEmptyLevelsAndEndsWithAll) {
  Dataset d;
  d.add_variable("y", {1, 2, 4, 3, 5, 9, 1, 2}).add_factor("g", {"a", "a", "a", "b", "b", "b", "a", "b"});
  const auto sub = d.select_rows({0, 1, 2, 6});  // only level a, level b kept but empty
  const auto rows = ks_normal_by(sub, "y", "g");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].group, "g=a");
  EXPECT_EQ(rows[1].group, "all");
  EXPECT_EQ(rows[1].ks.n, 4u);
  EXPECT_EQ(ks_normal_by(d, "y", "").size(), 1u);
}

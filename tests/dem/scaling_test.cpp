// Particle-size scaling (scaling.hpp): the rule's exponents (Thakur, Ooi & Ahmadian 2016:
// stiffness ~ d, adhesive force ~ d^2; JKR gamma ~ d) and the property they exist for: each law,
// driven through the same strain path (overlap / d) on particles s times larger with the scaled
// interaction, gives s^2 times the force (Feng & Owen 2014's exact scaling, stress ~ F / d^2).
#include <gtest/gtest.h>

#include <cmath>

#include "draftlab/core/error.hpp"
#include "draftlab/dem/contact/model.hpp"
#include "draftlab/dem/scaling.hpp"
#include "support.hpp"

namespace draftlab::dem {
namespace {

Interaction eepa(double n, double chi, double k1) {
  Interaction in{.restitution = 0.4, .static_friction = 0.5, .rolling_friction = 0.05};
  in.normal = NormalLaw::eepa;
  in.eepa = {.loading_stiffness = k1, .plasticity_ratio = 0.6, .adhesive_stiffness = n == 1 ? 5e3 : 1e6,
             .constant_pull_off_N = 0.004, .exponent = n, .adhesion_exponent = chi};
  return in;
}

TEST(Scaling, ExponentsFollowForceSquaredStiffnessLinear) {
  Interaction in = eepa(1.0, 1.5, 1e4);
  in.surface_energy_J_per_m2 = 5;  // carried along (used by a JKR pair)
  in.cohesion_energy_density_J_per_m3 = 3e4;
  const Interaction out = scale_interaction(in, 0.004, 0.008);  // s = 2
  EXPECT_DOUBLE_EQ(out.surface_energy_J_per_m2, 10);              // gamma ~ d
  EXPECT_DOUBLE_EQ(out.eepa.loading_stiffness, 2e4);              // n = 1: k1 ~ d
  EXPECT_DOUBLE_EQ(out.eepa.adhesive_stiffness, 5e3 * std::sqrt(2.0));  // chi = 3/2: k_adh ~ d^(1/2)
  EXPECT_DOUBLE_EQ(out.eepa.constant_pull_off_N, 0.016);          // f0 ~ d^2
  EXPECT_EQ(out.eepa.plasticity_ratio, in.eepa.plasticity_ratio);
  EXPECT_EQ(out.cohesion_energy_density_J_per_m3, in.cohesion_energy_density_J_per_m3);  // F = k A, A ~ d^2
  EXPECT_EQ(out.static_friction, in.static_friction);
  EXPECT_EQ(out.rolling_friction, in.rolling_friction);
  EXPECT_EQ(out.restitution, in.restitution);
  const Interaction back = scale_interaction(out, 0.008, 0.004);
  EXPECT_DOUBLE_EQ(back.eepa.adhesive_stiffness, in.eepa.adhesive_stiffness);
  EXPECT_THROW(scale_interaction(in, 0.0, 0.004), InputError);
  EXPECT_THROW(scale_interaction(in, 0.004, -1.0), InputError);
}

// Normal force along a strain path for a sphere pair of radius R (history carried).
std::vector<double> forces(const Interaction& in, double R, const std::vector<double>& strain) {
  const PairCoefficients c = pair_coefficients(testing::soil(), testing::soil(), in);
  Vec3 shear = Vec3::Zero(), roll = Vec3::Zero();
  std::uint8_t touching = 0;
  double plastic = 0;
  std::vector<double> out;
  for (double e : strain) {
    const double d = e * 2 * R;
    contact::Geometry g{.n = Vec3::UnitX(), .overlap = d, .r_eff = R / 2, .m_eff = 1e-3, .arm_i = R - d / 2,
                        .arm_j = R - d / 2, .v_rel = Vec3::Zero(), .omega_i = Vec3::Zero(),
                        .omega_j = Vec3::Zero(), .wall = false, .radius_i = R, .radius_j = R,
                        .dist = 2 * R - d, .inv_dist = 1 / (2 * R - d)};
    out.push_back(contact::evaluate(c, g, {&shear, &roll, &touching, &plastic}, 1e-6).normal_force);
  }
  return out;
}

TEST(Scaling, EveryLawGivesForceTimesScaleSquaredAtTheSameStrain) {
  std::vector<double> strain;  // load to 1 %, unload to 0.2 % (EEPA's adhesive branch), reload to 1.5 %
  for (int k = 1; k <= 100; ++k) strain.push_back(0.01 * k / 100);
  for (int k = 99; k >= 20; --k) strain.push_back(0.01 * k / 100);
  for (int k = 21; k <= 150; ++k) strain.push_back(0.01 * k / 100);
  Interaction hertz{.restitution = 1.0, .static_friction = 0.5};
  Interaction jkr = hertz;
  jkr.normal = NormalLaw::jkr;
  jkr.surface_energy_J_per_m2 = 5;
  Interaction sjkr = hertz;
  sjkr.cohesion = Cohesion::sjkr;
  sjkr.cohesion_energy_density_J_per_m3 = 5e4;
  const Interaction laws[] = {hertz, jkr, sjkr, eepa(1.0, 1.0, 1e4), eepa(1.5, 1.5, 2e6), eepa(1.5, 1.0, 2e6),
                              eepa(1.5, 1.5, 0.0) /* k1 from E* */};
  const double d0 = 0.008;
  for (const Interaction& in : laws) {
    const std::vector<double> base = forces(in, d0 / 2, strain);
    for (double s : {0.5, 3.125}) {  // 4 mm and 25 mm particles from 8 mm
      const std::vector<double> scaled = forces(scale_interaction(in, d0, s * d0), s * d0 / 2, strain);
      double largest = 0;
      for (double f : base) largest = std::max(largest, std::abs(f));
      ASSERT_GT(largest, 0.0);
      for (std::size_t k = 0; k < strain.size(); ++k)
        ASSERT_NEAR(scaled[k], s * s * base[k], 1e-9 * s * s * largest)
            << "law " << static_cast<int>(in.normal) << " cohesion " << static_cast<int>(in.cohesion) << " s " << s
            << " strain " << strain[k];
    }
  }
}

}  // namespace
}  // namespace draftlab::dem

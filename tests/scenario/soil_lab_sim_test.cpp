// The virtual soil lab on small samples of `fast` particles (12.5 mm spheres): physical trends
// any granular soil shows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "draftlab/scenario/soil_lab.hpp"

using namespace draftlab::scenario;

namespace {

// The `small` lab, smaller still: a shear box 7 particle diameters square, halves 2 diameters
// deep (about 230 spheres), rained in and only seated, so that three normal stresses cost seconds.
LabSetup shear_setup(double mu_s, double mu_r) {
  LabSetup s;
  s.fidelity = fidelity_preset("fast");
  s.geometry = lab_geometry("small");
  s.geometry.shear_length_d = 7;
  s.geometry.shear_half_height_d = 2;
  s.contact = {.surface_energy_J_per_m2 = 0, .restitution = 0.2, .static_friction = mu_s, .rolling_friction = mu_r};
  return s;
}

MohrCoulomb shear(double mu_s, double mu_r) {
  const ShearResult r = run_shear_test(shear_setup(mu_s, mu_r), {10, 20, 40});
  std::printf("mu_s %.2f mu_r %.2f: ", mu_s, mu_r);
  for (const ShearCurve& c : r.curves) std::printf("(%.1f kPa, peak %.2f) ", c.normal_stress_kPa, c.peak_shear_kPa);
  std::printf("-> c %.2f kPa (se %.2f), phi %.2f deg (se %.2f); %ld particles, %.1f kg/m3\n", r.peak.cohesion_kPa,
              r.peak.cohesion_se_kPa, r.peak.friction_angle_deg, r.peak.friction_angle_se_deg, r.sample.particles,
              r.sample.bulk_density_kg_per_m3);
  return r.peak;
}

}  // namespace

// Frictionless, cohesionless spheres still have a little macroscopic friction from their fabric:
// 5.76 deg in homogeneous simple shear (Peyneau & Roux 2008, Phys. Rev. E 77, 011307); a box ten
// grains across adds its walls. Friction between the spheres raises the angle (Table 5.10's 0.4
// and more; with rolling resistance, as the soil's contact set has).
TEST(ShearBox, FrictionlessSpheresHaveNearlyNoFrictionAngleAndFrictionRaisesIt) {
  const MohrCoulomb none = shear(0, 0);
  EXPECT_LT(none.friction_angle_deg, 10);
  const MohrCoulomb some = shear(0.4, 0.06);
  EXPECT_GT(some.friction_angle_deg, none.friction_angle_deg + 5);
}

// A denser bed (compressed by the platen to 40 kPa and unloaded) resists the cone more than the
// same particles rained in and only seated.
TEST(Cone, ConeIndexRisesWithBulkDensity) {
  LabSetup s;
  s.fidelity = fidelity_preset("fast");
  s.geometry = lab_geometry("small");
  s.geometry.cone_bed_depth_d = 8;
  s.geometry.cone_speed_m_per_s = 0.15;
  const ConeResult loose = run_cone_test(s);
  s.preparation = parse_preparation("stress:40");
  const ConeResult dense = run_cone_test(s);
  for (const ConeResult* r : {&loose, &dense})
    std::printf("bed %.1f kg/m3 (pre-consolidation %.1f kPa, %ld particles): cone index %.1f kPa (se %.1f), cone %.0f mm "
                "in %.0f mm\n",
                r->sample.bulk_density_kg_per_m3, r->sample.preconsolidation_kPa, r->sample.particles,
                r->cone_index_mean_kPa, r->cone_index_se_kPa, r->cone_diameter_m * 1000, r->container_width_m * 1000);
  EXPECT_GT(dense.sample.bulk_density_kg_per_m3, loose.sample.bulk_density_kg_per_m3);
  EXPECT_GT(dense.cone_index_mean_kPa, loose.cone_index_mean_kPa + 2 * std::hypot(dense.cone_index_se_kPa, loose.cone_index_se_kPa));
}

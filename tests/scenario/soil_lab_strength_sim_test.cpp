// The triaxial test's friction angle on cohesionless `fast` spheres (small lab, rained-in beds):
// near zero without friction, and rising with it. This is the check that caught the step that
// made frictional samples as weak as frictionless ones (dem::System::contact_time_step_s).
#include <gtest/gtest.h>

#include <cstdio>

#include "draftlab/scenario/soil_lab.hpp"

using namespace draftlab::scenario;

namespace {

TriaxialResult triaxial(double mu_s) {
  LabSetup setup;
  setup.fidelity = fidelity_preset("fast");
  setup.contact = {.surface_energy_J_per_m2 = 0, .restitution = 0.2, .static_friction = mu_s, .rolling_friction = 0};
  setup.geometry = lab_geometry("small");
  const TriaxialResult r = run_triaxial_test(setup, {10, 20, 40});
  std::printf("mu_s %.1f: phi %.2f deg (se %.2f), c %.2f kPa (se %.2f); deviators", mu_s, r.fit.friction_angle_deg,
              r.fit.friction_angle_se_deg, r.fit.cohesion_kPa, r.fit.cohesion_se_kPa);
  for (const TriaxialPoint& p : r.points) std::printf(" %.1f (sigma3 %.1f)", p.peak_deviator_kPa, p.confining_kPa);
  std::printf(" kPa\n");
  return r;
}

}  // namespace

// Frictionless spheres: Peyneau & Roux 2008 (Phys. Rev. E 78, 011307) find a macroscopic friction
// of ~0.1 (phi ~5.8 deg) in homogeneous shear; a walled cell of six grains a side adds a little
// (measured 7.4 deg). With sliding friction 0.5 and free rolling, sphere packings reach 20-25 deg
// at the critical state (e.g. Thornton 2000, Geotechnique 50(1); 22.9 deg here at mu_s 0.4): the
// angle must rise by well over ten degrees, and a cohesionless soil shows no cohesion worth the name.
TEST(SoilLabStrength, TriaxialPhiIsNearZeroWithoutFrictionAndRisesWithIt) {
  const TriaxialResult smooth = triaxial(0.0), rough = triaxial(0.5);
  EXPECT_LT(smooth.fit.friction_angle_deg, 12.0);
  EXPECT_GT(rough.fit.friction_angle_deg, 18.0);
  EXPECT_GT(rough.fit.friction_angle_deg, smooth.fit.friction_angle_deg + 10.0);
  EXPECT_LT(rough.fit.cohesion_kPa, 3.0);
  // Each deviator grows with the confinement (a Coulomb material), not a cap.
  for (std::size_t i = 1; i < rough.points.size(); ++i)
    EXPECT_GT(rough.points[i].peak_deviator_kPa, 1.3 * rough.points[i - 1].peak_deviator_kPa);
}

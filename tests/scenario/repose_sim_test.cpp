// The angle-of-repose experiment at `fast` fidelity: physical trends any granular material
// shows (the thesis's Appendix C varies the same parameters).
#include <gtest/gtest.h>

#include "draftlab/scenario/repose.hpp"

using namespace draftlab::scenario;

namespace {

double angle(double mu_s, double mu_r, double gamma = 5.0) {
  ContactParameters p;
  p.static_friction = mu_s;
  p.rolling_friction = mu_r;
  p.surface_energy_J_per_m2 = gamma;
  const ReposeResult r = run_repose(fidelity_preset("fast"), p);
  std::printf("mu_s %.2f mu_r %.2f gamma %.1f: %.1f deg (spread %.1f, %d azimuths, %ld particles, %.1f s)\n", mu_s,
              mu_r, gamma, r.angle.mean_deg, r.angle.spread_deg, r.angle.fitted_azimuths, r.particles, r.wall_s);
  return r.angle.mean_deg;
}

}  // namespace

// A steeper stable slope needs more friction: the limit slope of a frictional surface layer is
// tan(angle) ~ mu (Coulomb); more static friction gives a steeper heap.
TEST(Repose, AngleRisesWithStaticFriction) { EXPECT_GT(angle(0.6, 0.06), angle(0.2, 0.06) + 3.0); }

// Rolling resistance stops spheres rolling down the flank (Zhou et al. 1999, Physica A 269:
// the angle of repose of spheres rises with the rolling friction coefficient).
TEST(Repose, AngleRisesWithRollingFriction) { EXPECT_GT(angle(0.4, 0.12), angle(0.4, 0.0) + 3.0); }

// Frictionless, cohesionless spheres cannot hold a slope: the heap spreads into a flat layer.
TEST(Repose, FrictionlessSpheresSpreadFlat) { EXPECT_LT(angle(0.0, 0.0, 0.0), 5.0); }

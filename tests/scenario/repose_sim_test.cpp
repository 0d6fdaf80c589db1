// The angle-of-repose experiment at `fast` fidelity: physical trends any granular material
// shows (the thesis's Appendix C varies the same parameters).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "draftlab/scenario/repose.hpp"

using namespace draftlab::scenario;

namespace {

// The `fast` experiment on a smaller heap, one heap per call: the 5 cm tube (555 spheres of 6 mm)
// instead of the preset's 10 cm one averaged over four heaps (4 x 2,300 spheres), a twentieth of
// the cost. The trends below are larger than one small heap's scatter.
Fidelity small_heap() {
  Fidelity f = fidelity_preset("fast");
  f.repose_cylinder_radius_m = 0.05;
  f.repose_repeats = 1;
  return f;
}

ReposeHeap heap(double mu_s, double mu_r, double gamma) {
  ContactParameters p;
  p.static_friction = mu_s;
  p.rolling_friction = mu_r;
  p.surface_energy_J_per_m2 = gamma;
  const ReposeResult r = run_repose(small_heap(), p);
  const ReposeHeap& h = r.heaps.front();
  std::printf("mu_s %.2f mu_r %.2f gamma %.1f: %.1f deg%s (spread %.1f, %d azimuths, %ld particles, %ld carried, "
              "%.1f s)\n",
              mu_s, mu_r, gamma, h.angle_deg, h.standing ? " standing" : "", h.angle.spread_deg,
              h.angle.fitted_azimuths, h.particles, h.carried, r.wall_s);
  return h;
}

// Without cohesion, so that friction alone sets the slope (JKR lumps make a small heap ragged).
HeapAngle angle(double mu_s, double mu_r, double gamma = 0.0) {
  const ReposeHeap h = heap(mu_s, mu_r, gamma);
  EXPECT_FALSE(h.standing);
  return h.angle;
}

// The higher angle exceeds the lower by more than twice the standard error of the difference
// (the azimuths' spread over the root of their number): a rise at about 95 % confidence.
void expect_rise(const HeapAngle& low, const HeapAngle& high) {
  const double se = std::hypot(low.spread_deg / std::sqrt(std::max(1, low.fitted_azimuths)),
                               high.spread_deg / std::sqrt(std::max(1, high.fitted_azimuths)));
  EXPECT_GT(high.mean_deg - low.mean_deg, std::max(2 * se, 1.0))
      << low.mean_deg << " -> " << high.mean_deg << " deg, standard error " << se;
}

}  // namespace

// A steeper stable slope needs more friction: the limit slope of a frictional surface layer is
// tan(angle) ~ mu (Coulomb); more static friction gives a steeper heap.
TEST(Repose, AngleRisesWithStaticFriction) { expect_rise(angle(0.2, 0.06), angle(0.6, 0.06)); }

// Rolling resistance stops spheres rolling down the flank (Zhou et al. 1999, Physica A 269:
// the angle of repose of spheres rises with the rolling friction coefficient).
TEST(Repose, AngleRisesWithRollingFriction) { expect_rise(angle(0.4, 0.0), angle(0.4, 0.12)); }

// Frictionless, cohesionless spheres cannot hold a slope: the heap spreads into a flat layer.
TEST(Repose, FrictionlessSpheresSpreadFlat) { EXPECT_LT(angle(0.0, 0.0, 0.0).mean_deg, 3.0); }

// Cohesion steepens a heap (the JKR pull-off holds spheres on a slope friction alone would let
// slide), and the lifted tube must not take the fill with it: with the soil's own cohesion on the
// tube wall, 75-92 of 555 spheres rose with the tube and more surface energy gave a lower angle
// (docs/studies/2026-12-12-fast-repose-calibration.md). Table 5.10's friction, surface energy 0 against 5 J/m2.
TEST(Repose, CohesionSteepensTheHeapAndTheTubeCarriesNothing) {
  const ReposeHeap dry = heap(0.4, 0.06, 0.0), cohesive = heap(0.4, 0.06, 5.0);
  ASSERT_FALSE(cohesive.standing);
  expect_rise(dry.angle, cohesive.angle);
  EXPECT_EQ(cohesive.carried, 0);
}

// The rest rule (Fidelity::repose_rest_sink_m_per_s) settles on after the lift until the heap
// stops sinking. A heap without cohesion is a dissipative pile whose motion only dies away (no
// energy enters once the tube is gone), so within the cap it must be found at rest: at least one
// window past the fixed settle, its last window's sink below the rule's rate, the angle its own.
TEST(Repose, RestRuleWaitsUntilTheHeapStopsSinking) {
  Fidelity f = small_heap();
  f.repose_rest_sink_m_per_s = 0.0005;
  f.repose_max_settle_time_s = 1.0;
  ContactParameters p;
  p.surface_energy_J_per_m2 = 0;
  const ReposeHeap h = run_repose(f, p).heaps.front();
  std::printf("at rest after %.1f s, sinking %.3f mm/s, %.1f deg\n", h.settle_after_lift_s, h.sink_m_per_s * 1000,
              h.angle_deg);
  EXPECT_FALSE(h.moving);
  EXPECT_FALSE(h.standing);
  EXPECT_LT(h.sink_m_per_s, f.repose_rest_sink_m_per_s);
  EXPECT_GE(h.settle_after_lift_s, f.repose_settle_time_s + 0.1 - 1e-9);
  EXPECT_DOUBLE_EQ(h.angle_deg, h.angle.mean_deg);
}

// The rule measures sinking over 0.1 s windows past the fixed settle: a cap that leaves no window
// could never find a heap at rest, so it is refused before any simulation.
TEST(Repose, RestRuleNeedsRoomForOneWindow) {
  Fidelity f = small_heap();
  f.repose_rest_sink_m_per_s = 0.0005;
  f.repose_max_settle_time_s = f.repose_settle_time_s;
  EXPECT_THROW(run_repose(f, ContactParameters{}), std::invalid_argument);
}

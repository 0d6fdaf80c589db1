// The platen bed: rained in, compressed by a platen to a target and unloaded (fast particles,
// a small container).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "draftlab/scenario/platen_bed.hpp"

using namespace draftlab::scenario;

namespace {

// A container six `fast` particle diameters (25 mm) square and deep: about 250 spheres.
Container small_container() { return {.length_m = 0.15, .width_m = 0.15, .sample_height_m = 0.15, .walls = {}}; }

// The thesis's Table 5.10 set (JKR 5 J/m2 at 4 mm, scaled to the 12.5 mm spheres): the cohesion
// holds the rained-in bed open, and the platen collapses it (frictional spheres without cohesion
// rain in near their densest random packing and spring back from the platen).
ContactParameters table_5_10() { return {}; }

}  // namespace

// The asked bulk density is the one measured after the unloading (mass / mould volume, as a core
// ring gives it): within 2 % (issue 19), above the rained-in bed's.
TEST(PlatenBed, ReachesTheAskedBulkDensityWithinTwoPercent) {
  Fidelity f = fidelity_preset("fast");
  f.particle_density_kg_per_m3 = 2200;
  const PreparedSample rained = prepare_sample(f, table_5_10(), {}, small_container());
  Preparation prep;
  prep.mode = PlatenMode::bulk_density;
  // 3 % denser than the rained (and seated) bed. Hertz-JKR spheres keep only what their cohesion
  // holds after unloading: asked 5 %, the six cycles ended 1.9 % short, and 2.6 % after a change of
  // the JKR solve at 1e-13 (a chaotic packing); a secant push reached the 30 % overlap limit. A
  // denser bed needs a plastic law (EEPA, SoilLab tests).
  prep.target = 1.03 * rained.bulk_density_kg_per_m3;
  // The 2 %: with the step held stable under the platen (keep_step_stable) the bed is as
  // stiff as its contacts make it and springs back by about half of what a cycle gains, so 1 %
  // took more than the six cycles (at the preset's step the spheres' rattling compacted it).
  prep.density_tolerance = 0.02;
  const PreparedSample bed = prepare_sample(f, table_5_10(), prep, small_container());
  std::printf("rained %.1f kg/m3 (solid fraction %.3f, %ld particles); asked %.1f: got %.1f (solid fraction %.3f, "
              "whole mould %.1f) after %d cycles, pre-consolidation %.1f kPa, %.1f s wall\n",
              rained.bulk_density_kg_per_m3, rained.solid_fraction, rained.particles, prep.target,
              bed.bulk_density_kg_per_m3, bed.solid_fraction, bed.mould_bulk_density_kg_per_m3, bed.cycles,
              bed.preconsolidation_kPa, bed.wall_s);
  EXPECT_NEAR(bed.bulk_density_kg_per_m3, prep.target, 0.02 * prep.target);
  EXPECT_TRUE(bed.target_met);
  EXPECT_GT(bed.preconsolidation_kPa, 0);
  EXPECT_NEAR(bed.solid_fraction, bed.bulk_density_kg_per_m3 / 2200, 1e-12);
  EXPECT_LT(rained.preconsolidation_kPa, 2 * Preparation{}.seating_kPa);  // only seated
}

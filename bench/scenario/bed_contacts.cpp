// bed_contacts [fractions=0.7,0.35] [seeds=0,1]
//
// What the step rule's fraction changes in a made `check` bed besides its density: the sphere-sphere
// contacts per particle (active: touching, or held by JKR beyond touching), the contacts on the walls
// and floor, the Hertz energy stored in the overlaps (the residual stress), the kinetic energy and the
// largest overlap, after the relax (docs/studies/2026-12-25-step-convergence.md).
#include <cstdio>

#include "draftlab/scenario/soil_bin.hpp"
#include "key_value_args.hpp"

using namespace draftlab;
using namespace draftlab::scenario;
using draftlab::bench::list_or;

int main(int argc, char** argv) {
  return draftlab::bench::run_probe("bed_contacts", argc, argv, {"fractions", "seeds"}, [](const auto& a) {
    const auto fractions = list_or<double>(a, "fractions", "0.7,0.35");
    const auto seeds = list_or<long>(a, "seeds", "0,1");
    std::printf("fraction,seed,particles,bulk_density_kg_per_m3,contacts_per_particle,surface_contacts,"
                "hertz_energy_J,kinetic_energy_J,max_overlap_ratio\n");
    for (double fr : fractions)
      for (long seed : seeds) {
        Fidelity f = fidelity_preset("check");
        f.stable_step_fraction = fr;
        f.bed_seed = static_cast<int>(seed);
        const Bed bed = make_bed(f, ContactParameters{}, 1);
        const dem::System& s = bed.system;
        std::printf("%g,%ld,%ld,%.1f,%.4f,%zu,%.6g,%.6g,%.4f\n", fr, seed, bed.info.particles,
                    bed.info.bulk_density_kg_per_m3,
                    2.0 * static_cast<double>(s.contact_count()) / static_cast<double>(bed.info.particles),
                    s.surface_contact_count(), s.elastic_energy_J(), s.kinetic_energy_J(), s.max_overlap_ratio());
      }
  });
}

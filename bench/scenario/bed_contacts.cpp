// bed_contacts [fractions=0.7,0.35] [seeds=0,1]
//
// What the step rule's fraction changes in a made `check` bed besides its density: the sphere-sphere
// contacts per particle (active: touching, or held by JKR beyond touching), the contacts on the walls
// and floor, the Hertz energy stored in the overlaps (the residual stress), the kinetic energy and the
// largest overlap, after the relax (docs/studies/2026-12-25-step-convergence.md).
#include <cstdio>
#include <stdexcept>

#include "draftlab/scenario/soil_bin.hpp"
#include "key_value_args.hpp"

using namespace draftlab;
using namespace draftlab::scenario;
using draftlab::bench::list;

int main(int argc, char** argv) {
  try {
    const auto a = draftlab::bench::parse_args(argc, argv);
    draftlab::bench::require_known(a, {"fractions", "seeds"});
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    std::printf("fraction,seed,particles,bulk_density_kg_per_m3,contacts_per_particle,surface_contacts,"
                "hertz_energy_J,kinetic_energy_J,max_overlap_ratio\n");
    for (double fr : list<double>(a.count("fractions") ? a.at("fractions") : "0.7,0.35"))
      for (long seed : list<long>(a.count("seeds") ? a.at("seeds") : "0,1")) {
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
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bed_contacts: %s\n", e.what());
    return 2;
  }
}

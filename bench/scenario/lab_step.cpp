// lab_step [fractions=0.7,0.35,0.175] [seeds=1,2] [normal_kPa=2,5,10] [threads=1]
//
// The soil's strength against the time step: the direct shear box (soil_lab.hpp, "small" geometry)
// of the `check` preset's particles and Table 5.10's contacts, sample and shear both under
// keep_step_stable at each fraction of the contacts' stable step. At the stresses a 15 cm tine
// meets (overburden ~1.6 kPa) a draft that moves with the step through the soil's strength would
// show here as peak shear stresses that move with it, without the bin pass's noise. One line per
// fraction, seed and normal stress, then c and phi of each sample.
#include <cstdio>
#include <ctime>

#include "draftlab/scenario/soil_lab.hpp"
#include "key_value_args.hpp"

using namespace draftlab;
using namespace draftlab::scenario;
using draftlab::bench::list_or;

int main(int argc, char** argv) {
  return draftlab::bench::run_probe(
      "lab_step", argc, argv, {"fractions", "seeds", "normal_kPa", "threads"}, [](const auto& a) {
        const auto fractions = list_or<double>(a, "fractions", "0.7,0.35,0.175");
        const auto seeds = list_or<long>(a, "seeds", "1,2");
        const auto normal = list_or<double>(a, "normal_kPa", "2,5,10");
        std::printf("fraction,seed,normal_kPa,peak_shear_kPa,residual_shear_kPa,peak_displacement_mm,"
                    "bulk_density_kg_per_m3,cpu_s\n");
        for (double fr : fractions)
          for (long seed : seeds) {
            LabSetup setup;
            setup.fidelity = fidelity_preset("check");
            setup.fidelity.stable_step_fraction = fr;
            setup.geometry = lab_geometry("small");
            setup.seed = static_cast<std::uint64_t>(seed);
            setup.threads = static_cast<int>(draftlab::bench::number(a, "threads", 1));
            const double c0 = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
            const ShearResult r = run_shear_test(setup, normal);
            const double cpu = static_cast<double>(std::clock()) / CLOCKS_PER_SEC - c0;
            for (const ShearCurve& c : r.curves)
              std::printf("%g,%ld,%.4f,%.4f,%.4f,%.3f,%.1f,%.1f\n", fr, seed, c.normal_stress_kPa,
                          c.peak_shear_kPa, c.residual_shear_kPa, c.peak_displacement_mm,
                          r.sample.bulk_density_kg_per_m3, cpu);
            std::printf(
                "# fraction %g seed %ld: peak c %.3f +- %.3f kPa, phi %.2f +- %.2f deg; residual c %.3f kPa, "
                "phi %.2f deg\n",
                fr, seed, r.peak.cohesion_kPa, r.peak.cohesion_se_kPa, r.peak.friction_angle_deg,
                r.peak.friction_angle_se_deg, r.residual.cohesion_kPa, r.residual.friction_angle_deg);
          }
      });
}

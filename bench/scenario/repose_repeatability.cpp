// repose_repeatability KEY=VALUE...
//
// The angle-of-repose experiment (`fast` unless fidelity=thesis) for one contact set, one heap per
// factory seed, to measure how repeatable one heap's angle is (issue 7: a calibration needs an
// angle repeatable to well under a degree). Prints one line per heap and the mean, sample sd and
// standard error over the heaps; nothing is extrapolated.
//
//   repose_repeatability seeds=1,2,3,4 gamma=5 e=0.2 mus=0.4 mur=0.06 threads=1
//       [radius_mm=..] [tube_mm=..] [fill_mm=..] [lift_mps=..] [settle_s=..] [vtk=DIR]
//       [rest_mm_per_s=.. max_settle_s=..]   (Fidelity::repose_rest_sink_m_per_s, repose_max_settle_time_s)
//       [step_fraction=..]                    (Fidelity::time_step_fraction, of the smallest sphere's Rayleigh step)
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/repose.hpp"
#include "key_value_args.hpp"

using namespace draftlab::scenario;
using draftlab::bench::list;
using draftlab::bench::number;
using draftlab::bench::parse_args;

int main(int argc, char** argv) {
  try {
    const auto a = parse_args(argc, argv);
    draftlab::bench::require_known(
        a, {"e", "fidelity", "fill_mm", "gamma", "lift_mps", "max_settle_s", "mur", "mus", "radius_mm", "rest_mm_per_s", "seeds",
            "settle_s", "step_fraction", "threads", "tube_mm", "vtk"});
    Fidelity f = fidelity_preset(a.count("fidelity") ? a.at("fidelity") : "fast");
    f.repose_particle_radius_m = number(a, "radius_mm", f.repose_particle_radius_m * 1000) / 1000;
    f.repose_cylinder_radius_m = number(a, "tube_mm", f.repose_cylinder_radius_m * 1000) / 1000;
    f.repose_fill_height_m = number(a, "fill_mm", f.repose_fill_height_m * 1000) / 1000;
    f.repose_lift_speed_m_per_s = number(a, "lift_mps", f.repose_lift_speed_m_per_s);
    f.repose_settle_time_s = number(a, "settle_s", f.repose_settle_time_s);
    f.repose_rest_sink_m_per_s = number(a, "rest_mm_per_s", f.repose_rest_sink_m_per_s * 1000) / 1000;
    f.repose_max_settle_time_s = number(a, "max_settle_s", f.repose_max_settle_time_s);
    f.time_step_fraction = number(a, "step_fraction", f.time_step_fraction);
    // A step asked for is run even where the engine would refuse it for clumps (the thesis's 20 %).
    if (a.count("step_fraction")) f.max_rayleigh_fraction = 2;
    ContactParameters p;
    p.surface_energy_J_per_m2 = number(a, "gamma", p.surface_energy_J_per_m2);
    p.restitution = number(a, "e", p.restitution);
    p.static_friction = number(a, "mus", p.static_friction);
    p.rolling_friction = number(a, "mur", p.rolling_friction);
    ReposeOptions o;
    o.threads = static_cast<int>(number(a, "threads", 1));
    const std::vector<long> seeds = list<long>(a.count("seeds") ? a.at("seeds") : "1");
    std::printf("# %s\n# gamma %g e %g mus %g mur %g\n", describe(f).c_str(), p.surface_energy_J_per_m2,
                p.restitution, p.static_friction, p.rolling_friction);
    f.repose_repeats = 1;  // one heap per seed, each reported
    std::vector<double> angles;
    for (long seed : seeds) {
      o.seed = static_cast<std::uint64_t>(seed);
      if (a.count("vtk")) o.vtk_dir = a.at("vtk") + "/seed" + std::to_string(seed);
      const double c0 = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
      const ReposeResult r = run_repose(f, p, o);
      const double cpu = static_cast<double>(std::clock()) / CLOCKS_PER_SEC - c0;
      const ReposeHeap& h = r.heaps.front();
      angles.push_back(h.angle_deg);
      std::printf("seed %ld: %.2f deg%s%s (fitted %.2f, azimuth spread %.2f over %d), height %.1f mm, %ld particles, "
                  "%ld carried, settled %.1f s after the lift (mean height sinking %.2f mm/s at the end), %.1f s CPU\n",
                  seed, h.angle_deg, h.standing ? " standing" : "", h.moving ? " moving" : "", h.angle.mean_deg,
                  h.angle.spread_deg, h.angle.fitted_azimuths, h.angle.height_m * 1000, h.particles, h.carried,
                  h.settle_after_lift_s, h.sink_m_per_s * 1000, cpu);
      std::fflush(stdout);
    }
    double m = 0, ss = 0;
    for (double x : angles) m += x;
    m /= static_cast<double>(angles.size());
    for (double x : angles) ss += (x - m) * (x - m);
    const double sd = angles.size() > 1 ? std::sqrt(ss / static_cast<double>(angles.size() - 1)) : NAN;
    std::printf("mean %.2f deg, sd %.2f over %zu seeds, standard error %.2f\n", m, sd, angles.size(),
                sd / std::sqrt(static_cast<double>(angles.size())));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "repose_repeatability: %s\n", e.what());
    return 2;
  }
}

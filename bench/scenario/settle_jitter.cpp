// settle_jitter KEY=VALUE...
//
// Does a bed of the `thesis` preset's particles come to rest? Drops 1,500 particles (seed 5) into
// an 80 x 80 mm box and prints, every 0.05 s for 0.6 s, the bodies' median and 90th-percentile
// speed and mean spin. A settled bed's speeds fall towards zero; a step too large for the
// particles' stiffest mode leaves them jittering at a steady level instead
// (docs/studies/2026-12-12-thesis-repose-heap-and-time-step.md).
//
//   settle_jitter [step_fraction=F] [spheres=1|3] [rolling=cdt|epsd2] [gamma=5] [mur=0.06]
//       step_fraction: of the smallest sphere's Rayleigh step (default: the preset's);
//       spheres=1: single spheres of the same radius instead of the three-sphere clumps.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "draftlab/scenario/factory.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/soil_bin.hpp"
#include "key_value_args.hpp"

using namespace draftlab;
using namespace draftlab::scenario;
using draftlab::bench::number;
using draftlab::bench::parse_args;

int main(int argc, char** argv) {
  try {
    const auto a = parse_args(argc, argv);
    draftlab::bench::require_known(
        a, {"gamma", "mur", "rolling", "spheres", "step_fraction"});
    Fidelity f = fidelity_preset("thesis");
    f.time_step_fraction = number(a, "step_fraction", f.time_step_fraction);
    // This study runs the steps the engine refuses for clumps (the thesis's 20 %: 58 % of the
    // clumps' own stable step), to show what they do.
    f.max_rayleigh_fraction = 2;
    f.spheres_per_particle = static_cast<int>(number(a, "spheres", f.spheres_per_particle));
    const std::string rolling = a.count("rolling") ? a.at("rolling") : "cdt";
    if (rolling != "cdt" && rolling != "epsd2") throw std::invalid_argument("rolling=cdt or rolling=epsd2");
    ContactParameters p;
    p.surface_energy_J_per_m2 = number(a, "gamma", p.surface_energy_J_per_m2);
    p.rolling_friction = number(a, "mur", p.rolling_friction);

    const double R = f.particle_radius_m, box_m = 0.08, height_m = 0.3;
    SoilIds ids;
    dem::System s = make_soil_system(p, f, R, ids, 1);
    dem::Interaction in = soil_interaction(p, f, R);
    if (rolling == "epsd2") in.rolling = dem::Rolling::epsd2;
    s.set_interaction(ids.soil, ids.soil, in);
    s.set_interaction(ids.soil, ids.steel, in);
    s.add_box({0, 0, 0}, {box_m, box_m, height_m}, ids.steel, true);
    FactorySpec fs;
    fs.count = 1500;
    fs.size = f.size;
    fs.bounding_radius_m = bounding_radius_m(f, R);
    fs.seed = 5;
    const double rb = fs.bounding_radius_m * f.size.max_scale;
    fs.region = {{rb, rb, rb}, {box_m - rb, box_m - rb, height_m}};
    fs.attempts = 100;
    ParticleFactory factory(fs);
    for (const Placement& pl : factory.place_due(0, s.sphere_positions(), s.sphere_radii()))
      add_particle(s, f, R, ids.soil, pl);
    s.set_time_step(bed_time_step_s(f));
    std::printf("# %d sphere(s) per particle, rolling %s, gamma %g J/m2, mu_r %g: %zu particles, dt %.4g s (%.4g of the "
                "smallest sphere's Rayleigh step)\n",
                f.spheres_per_particle, rolling.c_str(), p.surface_energy_J_per_m2, p.rolling_friction, s.body_count(),
                s.time_step_s(), f.time_step_fraction);
    const long chunk = static_cast<long>(0.05 / s.time_step_s());
    for (int k = 1; k <= 12; ++k) {
      s.run(chunk);
      std::vector<double> speed;
      double spin = 0;
      for (const dem::BodyState& b : s.bodies()) {
        speed.push_back(b.velocity.norm());
        spin += b.angular_velocity.norm();
      }
      std::sort(speed.begin(), speed.end());
      std::printf("t %.2f s: median speed %.3f mm/s, 90th percentile %.3f mm/s, mean spin %.3f rad/s\n", s.time_s(),
                  speed[speed.size() / 2] * 1000, speed[speed.size() * 9 / 10] * 1000,
                  spin / static_cast<double>(speed.size()));
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "settle_jitter: %s\n", e.what());
    return 2;
  }
}

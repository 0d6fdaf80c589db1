// scenario_cost FIDELITY STEPS [THREADS]
//
// Builds the preset's bin with the full particle count placed loosely in it (as the factory
// does before they fall), times STEPS steps, and extrapolates the study: bed fill + settle +
// relax once, then 24 treatments (4 rakes x 3 depths x 2 speeds), each a tine pass over the
// preset's travel. Everything printed is either measured or labelled as extrapolated.
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "draftlab/core/units.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/soil_bin.hpp"

using namespace draftlab;
using namespace draftlab::scenario;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: scenario_cost FIDELITY STEPS [THREADS]\n");
    return 2;
  }
  const Fidelity f = fidelity_preset(argv[1]);
  const long steps = std::atol(argv[2]);
  const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
  const double R = f.particle_radius_m;
  SoilIds ids;
  dem::System s = make_soil_system({}, f, R, ids, threads);
  s.add_box({0, 0, 0}, {f.bin_length_m, f.bin_width_m, f.bin_height_m}, ids.steel, true);
  const double max_scale = f.size.kind == SizeKind::fixed ? f.size.scale : f.size.max_scale;
  const double rb = bounding_radius_m(f, R) * max_scale;
  const double vp = mean_particle_volume_m3(f);
  const double plan = f.bin_length_m * f.bin_width_m;
  const long count = planned_bed_particles(f);
  FactorySpec fs;
  fs.count = count;
  fs.size = f.size;
  fs.bounding_radius_m = bounding_radius_m(f, R);
  fs.region = {{rb, rb, rb}, {f.bin_length_m - rb, f.bin_width_m - rb, count * vp / (plan * 0.25)}};
  fs.attempts = 100;
  ParticleFactory factory(fs);
  const auto t_place = std::chrono::steady_clock::now();
  for (const Placement& p : factory.place_due(0)) add_particle(s, f, R, ids.soil, p);
  const double place_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_place).count();
  s.set_time_step(bed_time_step_s(f));
  s.run(20);  // neighbour lists built outside the timing
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  s.run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // CPU time of all threads: on a shared machine the wall time also counts the waits for a core.
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double per_sphere_step = wall / (static_cast<double>(steps) * static_cast<double>(s.sphere_count()));
  std::printf("measured: fidelity %s, %zu particles (%zu spheres, %ld not placed), dt %.3g s, %ld steps in %.2f s "
              "(%.3g sphere-steps/s), %.2f s CPU (%.3g sphere-steps per CPU s), placement %.1f s\n",
              f.name.c_str(), s.body_count(), s.sphere_count(), factory.failed(), s.time_step_s(), steps, wall,
              1.0 / per_sphere_step, cpu, static_cast<double>(steps) * static_cast<double>(s.sphere_count()) / cpu,
              place_s);
  // Extrapolation: fill (rate fill: count / rate of simulated time; drop fill: a 1 m fall,
  // ~0.45 s) + settle + relax, then each treatment's pass.
  const double fill_s = f.fill_rate_per_s > 0 ? count / f.fill_rate_per_s : 0.45;
  const double bed_sim_s = fill_s + f.settle_time_s + f.relax_time_s;
  const double travel = f.bin_length_m - f.tine_stop_before_end_m - f.tine_start_x_m;
  double tine_sim_s = 0;
  for (double v : {3.0, 5.0}) tine_sim_s += 12 * travel / units::kph_to_m_per_s(v);
  const double spheres = static_cast<double>(s.sphere_count());
  const double bed_wall = bed_sim_s / s.time_step_s() * spheres * per_sphere_step;
  const double tines_wall = tine_sim_s / s.time_step_s() * spheres * per_sphere_step;
  const double cpu_ratio = cpu / wall;
  std::printf("extrapolated (at the measured rate, full bed throughout): bed %.2f s simulated -> %.0f s wall; "
              "24 treatments %.2f s simulated -> %.0f s wall; study %.2f h wall as measured, %.2f h of CPU "
              "(%.2f h on the threads used if they had the cores to themselves)\n",
              bed_sim_s, bed_wall, tine_sim_s, tines_wall, (bed_wall + tines_wall) / 3600,
              (bed_wall + tines_wall) * cpu_ratio / 3600,
              (bed_wall + tines_wall) * cpu_ratio / 3600 / std::max(1, threads));
  return 0;
}

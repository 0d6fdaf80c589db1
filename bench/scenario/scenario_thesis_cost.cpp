// scenario_thesis_cost [THREADS] [LENGTH_M WIDTH_M BED_M]
//
// What the `thesis` fidelity really costs here, measured on a bed of the thesis's particles
// (clumps of three 4 mm spheres, Table 5.8's size distribution, the thesis time step) that is
// actually filled, settled, skimmed and relaxed, in a small bin (default 0.12 x 0.08 m, bed
// 0.07 m), with a thesis tine then driven through it for a fixed stretch. The small bin is the
// only change from the preset: the bed falls in at once and settles for 0.3 s (the preset's
// plate fill at 4000/s would take 23 s of simulated time), and the tine works 4 cm deep. The bed
// is made here, by make_bed's steps, with 25 % spare particles instead of its 8 %: with 8 %, the
// clumps settled to 0.0698 m, under the 0.07 m skim height, and make_bed refused the bed.
//
// Prints the measured rates (sphere-steps per second of wall and of CPU) for the bed and for the
// tine pass, then the 24-treatment study at the full preset, labelled as an extrapolation, with
// its formula: every phase's sphere-steps divided by the measured rate of that kind of phase.
// One CSV line per run goes to stdout after the text (the header first), for results/*.csv.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <vector>
#include <algorithm>

#include "draftlab/core/treatment.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/soil_bin.hpp"

using namespace draftlab;
using namespace draftlab::scenario;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A bed of the preset's particles dropped into the bin at once, settled, skimmed and relaxed.
Bed small_bed(const Fidelity& f, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const double R = f.particle_radius_m;
  SoilIds ids;
  Bed bed{make_soil_system({}, f, R, ids, threads), {}, ids.soil, ids.steel};
  dem::System& s = bed.system;
  s.add_box({0, 0, 0}, {f.bin_length_m, f.bin_width_m, f.bin_height_m}, ids.steel, true);
  const double vp = mean_particle_volume_m3(f);
  const double plan = f.bin_length_m * f.bin_width_m;
  const long count = static_cast<long>(plan * f.bed_height_m * 0.58 * 1.25 / vp);
  const double rb = bounding_radius_m(f, R) * f.size.max_scale;
  FactorySpec fs;
  fs.count = count;
  fs.size = f.size;
  fs.bounding_radius_m = bounding_radius_m(f, R);
  fs.seed = 20250101;
  fs.region = {{rb, rb, rb}, {f.bin_length_m - rb, f.bin_width_m - rb, std::max(count * vp / (plan * 0.25), f.bin_height_m)}};
  fs.attempts = 100;
  ParticleFactory factory(fs);
  for (const Placement& p : factory.place_due(0.0)) add_particle(s, f, R, ids.soil, p);
  s.set_time_step(bed_time_step_s(f));
  auto run_for = [&](double seconds) {
    const long steps = static_cast<long>(std::ceil(seconds / s.time_step_s()));
    s.run(steps);
    bed.info.sphere_steps += steps * static_cast<long>(s.sphere_count());
  };
  run_for(f.settle_time_s);
  const double top = bed_top_m(s, f);
  if (top < f.bed_height_m) throw std::runtime_error("the small bed settled to " + std::to_string(top) + " m");
  s.remove_bodies([&](const dem::BodyState& b) { return b.position.z() > f.bed_height_m; });
  run_for(f.relax_time_s);
  bed.info.surface_z_m = bed_top_m(s, f);
  bed.info.particles = static_cast<long>(s.body_count());
  bed.info.spheres = static_cast<long>(s.sphere_count());
  bed.info.factory_failed = factory.failed();
  bed.info.wall_s = since(t0);
  return bed;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  const Fidelity full = fidelity_preset("thesis");
  Fidelity f = full;
  f.name = "thesis-small-bin";
  f.bin_length_m = argc > 4 ? std::atof(argv[2]) : 0.12;
  f.bin_width_m = argc > 4 ? std::atof(argv[3]) : 0.08;
  f.bed_height_m = argc > 4 ? std::atof(argv[4]) : 0.07;
  f.bin_height_m = f.bed_height_m + 0.03;
  f.fill_rate_per_s = 0;
  f.settle_time_s = 0.3;
  f.relax_time_s = 0.05;
  f.tine_start_x_m = 0.05;

  const double c0 = cpu_seconds();
  Bed bed = small_bed(f, threads);
  const double bed_cpu = cpu_seconds() - c0;
  const double bed_rate_wall = static_cast<double>(bed.info.sphere_steps) / bed.info.wall_s;
  const double bed_rate_cpu = static_cast<double>(bed.info.sphere_steps) / bed_cpu;
  const double dt = bed.system.time_step_s();
  std::printf("measured: small thesis bed %.2f x %.2f m, %ld clumps (%ld spheres, %ld not placed), surface %.4f m, "
              "dt %.3g s; fill+settle+relax %.2f s simulated, %.3g sphere-steps in "
              "%.1f s wall / %.1f s CPU: %.3g sphere-steps/s wall, %.3g per CPU s\n",
              f.bin_length_m, f.bin_width_m, bed.info.particles, bed.info.spheres, bed.info.factory_failed,
              bed.info.surface_z_m, dt, f.settle_time_s + f.relax_time_s,
              static_cast<double>(bed.info.sphere_steps), bed.info.wall_s, bed_cpu, bed_rate_wall, bed_rate_cpu);

  Treatment t;
  t.speed_kph = 3;
  t.rake_deg = 45;
  t.depth_cm = 4;
  TineRunOptions o;
  o.threads = threads;
  o.duration_s = 0.02;
  const double c1 = cpu_seconds();
  const TineRun run = run_tine(bed, f, t, o);
  const double tine_cpu = cpu_seconds() - c1;
  const double tine_rate_wall = static_cast<double>(run.sphere_steps) / run.wall_s;
  const double tine_rate_cpu = static_cast<double>(run.sphere_steps) / tine_cpu;
  double draft_end = run.forces.draft_N.empty() ? 0 : run.forces.draft_N.back();
  std::printf("measured: tine (3 km/h, rake 45, 4 cm) %.3f s simulated, %.3g sphere-steps in %.1f s wall / %.1f s "
              "CPU: %.3g sphere-steps/s wall, %.3g per CPU s; %d contacts on the tine at the end, draft %.1f N "
              "(a start-up value, not a result)\n",
              *o.duration_s, static_cast<double>(run.sphere_steps), run.wall_s, tine_cpu, tine_rate_wall,
              tine_rate_cpu, run.contacts_at_end, draft_end);

  // The full preset, by the same rules: spheres = 3 per clump; the plate fill adds clumps at
  // fill_rate_per_s, so the spheres present grow linearly and the fill costs half the full
  // bed's sphere-steps over its duration; settle and relax run the full bed; each of the 24
  // passes runs the full bed over the preset's travel at its speed.
  const double clumps = static_cast<double>(planned_bed_particles(full));
  const double spheres = 3 * clumps;
  const double fill_s = clumps / full.fill_rate_per_s;
  // 4 rakes at each of 3 depths and 2 speeds.
  double passes_s = 0, travel_m = 0;
  for (double depth_cm : {15.0, 25.0, 40.0}) {
    const double travel = pass_length_m(full, units::cm_to_m(depth_cm));
    travel_m += travel / 3;
    for (double v : {3.0, 5.0}) passes_s += 4 * travel / units::kph_to_m_per_s(v);
  }
  const double ss_fill = 0.5 * spheres * fill_s / dt;
  const double ss_settle = spheres * (full.settle_time_s + full.relax_time_s) / dt;
  const double ss_tines = spheres * passes_s / dt;
  const double wall_h = ((ss_fill + ss_settle) / bed_rate_wall + ss_tines / tine_rate_wall) / 3600;
  const double cpu_h = ((ss_fill + ss_settle) / bed_rate_cpu + ss_tines / tine_rate_cpu) / 3600;
  std::printf("EXTRAPOLATED (not measured): thesis preset %.0f clumps = %.0f spheres, dt %.3g s.\n"
              "  fill %.1f s (%.0f clumps / %.0f per s) -> 0.5 x spheres x fill / dt = %.3g sphere-steps\n"
              "  settle + relax %.1f s -> spheres x t / dt = %.3g sphere-steps\n"
              "  24 passes: 12 x %.2f m (mean over the depths) at 3 km/h + 12 at 5 km/h = %.2f s -> spheres x t / dt = %.3g sphere-steps\n"
              "  at the measured rates (bed phases at the bed rate, passes at the tine rate): %.1f h wall with "
              "%d thread(s) on this machine as loaded now, %.1f h of CPU; the 1 h aim needs %.3g sphere-steps/s\n",
              clumps, spheres, dt, fill_s, clumps, full.fill_rate_per_s, ss_fill, full.settle_time_s + full.relax_time_s,
              ss_settle, travel_m, passes_s, ss_tines, wall_h, threads, cpu_h, (ss_fill + ss_settle + ss_tines) / 3600);
  std::printf("csv,threads,small_bin_m,clumps,spheres,dt_s,bed_sphere_steps,bed_wall_s,bed_cpu_s,tine_sphere_steps,"
              "tine_wall_s,tine_cpu_s,full_spheres,full_sphere_steps,extrapolated_wall_h,extrapolated_cpu_h\n");
  std::printf("csv,%d,%.2fx%.2fx%.2f,%ld,%ld,%.4g,%.6g,%.2f,%.2f,%.6g,%.2f,%.2f,%.0f,%.6g,%.2f,%.2f\n", threads,
              f.bin_length_m, f.bin_width_m, f.bed_height_m, bed.info.particles, bed.info.spheres, dt,
              static_cast<double>(bed.info.sphere_steps), bed.info.wall_s, bed_cpu,
              static_cast<double>(run.sphere_steps), run.wall_s, tine_cpu, spheres, ss_fill + ss_settle + ss_tines,
              wall_h, cpu_h);
  return 0;
}

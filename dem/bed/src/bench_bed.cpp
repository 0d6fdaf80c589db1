#include "draftlab/dem_bed/bench_bed.hpp"

#include <cmath>
#include <random>
#include <unordered_map>

#include "draftlab/core/error.hpp"

namespace draftlab::dem_bed {
namespace {

constexpr double kRadius = 0.004;

dem::Interaction soil_interaction() {
  dem::Interaction in;
  in.restitution = 0.2;
  in.static_friction = 0.4;
  in.rolling_friction = 0.06;
  in.rolling = dem::Rolling::epsd2;
  in.cohesion = dem::Cohesion::sjkr;
  in.cohesion_energy_density_J_per_m3 = 5.0e4;
  return in;
}

std::filesystem::path cache_file(const std::filesystem::path& dir, std::size_t spheres) {
  return dir / ("bench_bed_" + std::to_string(spheres) + ".dlckpt");
}

}  // namespace

Box bed_box(std::size_t spheres) {
  const double s = std::sqrt(static_cast<double>(spheres) / static_cast<double>(kAnchorSpheres));
  return {0.1 * s, 0.05 * s, 0.25};
}

dem::System make_unsettled_bed(std::size_t spheres, int threads) {
  if (spheres < 1) throw InputError({.field = "spheres"}, "the bed needs at least one sphere");
  dem::Settings st;
  st.gravity = dem::Vec3(0, 0, -9.81);
  st.threads = threads;
  st.skin_m = 0.002;  // as in.common: neighbor 0.002 bin
  dem::System sys(st);
  const int soil = sys.add_material({"soil", 1e7, 0.25, 1818});
  sys.set_interaction(soil, soil, soil_interaction());
  const Box box = bed_box(spheres);
  sys.add_box({-box.x_half_m, -box.y_half_m, 0}, {box.x_half_m, box.y_half_m, box.height_m}, soil, true);
  // Random sequential insertion in the anchor's region (4 mm inside the walls, z 4 mm .. 0.24 m),
  // on a hash grid of cell 2R for the overlap check.
  const double lo_x = -box.x_half_m + kRadius, hi_x = box.x_half_m - kRadius;
  const double lo_y = -box.y_half_m + kRadius, hi_y = box.y_half_m - kRadius;
  const double lo_z = kRadius, hi_z = 0.24 - kRadius;
  std::mt19937_64 rng(15485863);
  std::uniform_real_distribution<double> ux(lo_x, hi_x), uy(lo_y, hi_y), uz(lo_z, hi_z);
  std::unordered_map<long, std::vector<dem::Vec3>> cells;
  const double h = 2 * kRadius;
  auto key = [&](long i, long j, long k) { return (k * 4096 + j) * 4096 + i; };
  std::size_t placed = 0;
  for (long attempt = 0; placed < spheres; ++attempt) {
    if (attempt > 200 * static_cast<long>(spheres))
      throw InputError({.field = "spheres"}, "cannot place " + std::to_string(spheres) + " spheres without overlap");
    const dem::Vec3 p(ux(rng), uy(rng), uz(rng));
    const long i = static_cast<long>((p.x() - lo_x) / h), j = static_cast<long>((p.y() - lo_y) / h),
               k = static_cast<long>((p.z() - lo_z) / h);
    bool free = true;
    for (long dk = -1; dk <= 1 && free; ++dk)
      for (long dj = -1; dj <= 1 && free; ++dj)
        for (long di = -1; di <= 1 && free; ++di) {
          auto it = cells.find(key(i + di, j + dj, k + dk));
          if (it == cells.end()) continue;
          for (const dem::Vec3& q : it->second)
            if ((p - q).squaredNorm() < h * h) {
              free = false;
              break;
            }
        }
    if (!free) continue;
    cells[key(i, j, k)].push_back(p);
    sys.add_sphere(p, kRadius, soil);
    ++placed;
  }
  sys.set_time_step(0.2 * sys.rayleigh_time_step());
  return sys;
}

dem::System settled_bed(std::size_t spheres, int threads, const std::filesystem::path& cache_dir,
                        const std::function<void(long, long)>& progress) {
  const std::filesystem::path file = cache_file(cache_dir, spheres);
  if (std::filesystem::exists(file)) {
    try {
      dem::System sys = dem::System::read_checkpoint(file);
      sys.set_threads(threads);
      return sys;
    } catch (const InputError&) {
      // A bed cached by an older checkpoint format: settle it again and replace it.
    }
  }
  dem::System sys = make_unsettled_bed(spheres, threads);
  const long chunk = 1000;
  for (long done = 0; done < kSettleSteps; done += chunk) {
    if (progress) progress(done, kSettleSteps);
    sys.run(std::min(chunk, kSettleSteps - done));
  }
  std::filesystem::create_directories(cache_dir);
  sys.write_checkpoint(file);
  return sys;
}

BenchResult time_bed(dem::System& bed, long steps, int threads) {
  bed.set_threads(threads);
  // Lists built and bodies sorted afresh, as LIGGGHTS does after read_restart (its atoms are
  // sorted spatially at setup), so that the cached bed's order does not depend on its history.
  bed.request_rebuild();
  bed.run(kWarmupSteps);
  const auto t0 = std::chrono::steady_clock::now();
  bed.run(steps);
  const auto t1 = std::chrono::steady_clock::now();
  BenchResult r;
  r.spheres = bed.sphere_count();
  r.steps = steps;
  r.threads = threads;
  r.seconds = std::chrono::duration<double>(t1 - t0).count();
  r.particle_steps_per_s = static_cast<double>(r.spheres) * static_cast<double>(steps) / r.seconds;
  r.contacts = bed.contact_count();
  return r;
}

}  // namespace draftlab::dem_bed

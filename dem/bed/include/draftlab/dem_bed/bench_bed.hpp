#pragma once
// The DEM benchmark bed: 4 mm spheres of the thesis soil (G = 1e7 Pa, nu = 0.25, 1818 kg/m3),
// restitution 0.2, friction 0.4, rolling friction 0.06 (epsd2), SJKR cohesion 5e4 J/m3, in an
// open box of five walls, step 20 % of the Rayleigh step: the physics of
// bench/dem/liggghts/in.common. 4,787 spheres fill the anchor's 0.2 x 0.1 m box; other counts
// scale the box's plan area with the number, keeping the height.
#include <chrono>
#include <filesystem>
#include <functional>

#include "draftlab/dem/system.hpp"

namespace draftlab::dem_bed {

inline constexpr std::size_t kAnchorSpheres = 4787;
inline constexpr long kSettleSteps = 24000;  // as in.settle
inline constexpr long kWarmupSteps = 500;    // as in.bench, untimed

struct Box {
  double x_half_m, y_half_m, height_m;
};
Box bed_box(std::size_t spheres);

// Walls and spheres placed at random without overlap (seeded, so the same for every run).
dem::System make_unsettled_bed(std::size_t spheres, int threads);

// The settled bed: read from cache_dir if a checkpoint of it is there, otherwise settled and
// written there. progress(step, steps) is called now and then while settling.
dem::System settled_bed(std::size_t spheres, int threads, const std::filesystem::path& cache_dir,
                        const std::function<void(long, long)>& progress = {});

struct BenchResult {
  std::size_t spheres = 0;
  long steps = 0;
  int threads = 0;
  double seconds = 0;
  double particle_steps_per_s = 0;
  std::size_t contacts = 0;
};

// Runs kWarmupSteps untimed, then times `steps` steps (wall clock).
BenchResult time_bed(dem::System& bed, long steps, int threads);

}  // namespace draftlab::dem_bed

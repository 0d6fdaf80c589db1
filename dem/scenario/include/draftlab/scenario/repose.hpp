#pragma once
// The angle-of-repose test as a physical experiment (the lifted-cylinder variant of thesis
// 4.2.4's funnel test): a steel tube standing on a steel plate is filled with soil particles,
// they settle, the tube is lifted at a steady speed, the heap slumps and settles, and its angle
// is measured from the heap's surface (heap_angle.hpp) rather than with a protractor.
#include <filesystem>
#include <functional>
#include <optional>

#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/heap_angle.hpp"

namespace draftlab::scenario {

struct ReposeOptions {
  std::uint64_t seed = 1;
  int threads = 0;
  std::optional<std::filesystem::path> vtk_dir;       // ParaView frames of the test
  std::function<void(double done_fraction)> progress;  // now and then
};

struct ReposeResult {
  HeapAngle angle;
  long particles = 0;
  long sphere_steps = 0;  // spheres x steps: the cost measure
  double simulated_s = 0;
  double wall_s = 0;
};

ReposeResult run_repose(const Fidelity& f, const ContactParameters& p, const ReposeOptions& o = {});

}  // namespace draftlab::scenario

#pragma once
// The angle-of-repose test as a physical experiment (the lifted-cylinder variant of thesis
// 4.2.4's funnel test): a steel tube standing on a steel plate is filled with soil particles,
// they settle, the tube is lifted at a steady speed, the heap slumps and settles, and its angle
// is measured from the heap's surface (heap_angle.hpp) rather than with a protractor. One heap's
// angle depends on where the factory happened to put each particle, so the test builds
// Fidelity::repose_repeats heaps from consecutive seeds and reports their mean.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/heap_angle.hpp"

namespace draftlab::scenario {

struct ReposeOptions {
  std::uint64_t seed = 1;                              // of the first heap; heap k uses seed + k
  int threads = 0;
  std::optional<std::filesystem::path> vtk_dir;       // ParaView frames (DIR/heap_K/ with several heaps)
  std::function<void(double done_fraction)> progress;  // now and then, over all the heaps
};

struct ReposeHeap {
  std::uint64_t seed = 0;
  HeapAngle angle;
  // The fill stood as a column after the tube left (the flank could be fitted in fewer than half
  // the azimuths): a material that holds a vertical wall, counted as 90 deg.
  bool standing = false;
  // Still sinking when the rest rule's time ran out (Fidelity::repose_rest_sink_m_per_s): the
  // measured surface is a moment of a collapse, not a heap; counted as standing.
  bool moving = false;
  double settle_after_lift_s = 0;  // how long it settled after the lift
  double sink_m_per_s = 0;         // the spheres' mean height's fall over the last 0.1 s of settling
  double angle_deg = 0;  // angle.mean_deg, or 90 when standing or moving
  long particles = 0;
  long carried = 0;      // left above 1.2 fill heights (on or in the lifted tube): not in the heap
};

struct ReposeResult {
  double mean_deg = 0;            // over the heaps; 90 when any heap stood
  double standard_error_deg = 0;  // sample sd over the heaps / sqrt(heaps); 0 for one heap or standing
  bool standing = false;          // some heap stood as a column (or was still collapsing): the set is sticky
  std::vector<ReposeHeap> heaps;
  long sphere_steps = 0;  // spheres x steps over all heaps: the cost measure
  double simulated_s = 0;
  double wall_s = 0;
};

ReposeResult run_repose(const Fidelity& f, const ContactParameters& p, const ReposeOptions& o = {});

// run_repose in its pieces, so that the heaps (independent simulations) can run apart, on the
// ranks of mpirun (app/ranks.hpp): heap k of the set (seed o.seed + k, 0 <= k < repose_repeats),
// and the set's figures from all its heaps in order (wall_s left 0: the caller's to measure).
struct ReposeHeapRun {
  ReposeHeap heap;
  long sphere_steps = 0;
  double simulated_s = 0;
};
ReposeHeapRun run_repose_heap(const Fidelity& f, const ContactParameters& p, const ReposeOptions& o, int k);
ReposeResult repose_result(const Fidelity& f, const std::vector<ReposeHeapRun>& heaps);

}  // namespace draftlab::scenario

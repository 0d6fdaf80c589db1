#include "draftlab/scenario/repose.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "draftlab/dem/io/vtk.hpp"
#include "draftlab/scenario/soil.hpp"

namespace draftlab::scenario {
namespace {

// An open tube of triangles around the z axis (no caps), the wall of the repose cylinder.
dem::TriangleMesh tube(double radius, double z0, double z1, int segments) {
  dem::TriangleMesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z0);
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z1);
  }
  for (int i = 0; i < segments; ++i) {
    const int a = 2 * i, b = 2 * ((i + 1) % segments);
    // Facing the axis: the particles live inside.
    m.triangles.push_back({a, a + 1, b});
    m.triangles.push_back({b, a + 1, b + 1});
  }
  return m;
}

// The tube only holds the fill until it is lifted. With the soil's own cohesion and friction
// against it, the lifted tube carried the fill up with it (at 6 mm, surface energy 5 J/m2:
// 75-92 of 555 spheres left stuck on the tube, the rest dragged up and dropped into a ring with
// a pit at the centre), and more cohesion gave a *lower* "angle" (docs/studies/2026-12-12-fast-repose-calibration.md). A
// smooth, non-cohesive wall releases the column without shearing it, so the heap is made by the
// soil-on-soil contacts the calibration is about; it only changes the wall of this test.
dem::Interaction smooth_wall(const ContactParameters& p, const Fidelity& f, double particle_radius_m) {
  dem::Interaction in = soil_interaction(p, f, particle_radius_m);
  in.cohesion = dem::Cohesion::none;
  in.surface_energy_J_per_m2 = 0;
  in.static_friction = 0;
  in.rolling_friction = 0;
  return in;
}

using HeapRun = ReposeHeapRun;

HeapRun run_one_heap(const Fidelity& f, const ContactParameters& p, std::uint64_t seed, int threads,
                     const std::optional<std::filesystem::path>& vtk_dir,
                     const std::function<void(double)>& progress) {
  const double R = f.repose_particle_radius_m;
  SoilIds ids;
  dem::System s = make_soil_system(p, f, R, ids, threads);
  s.add_plane({{0, 0, 0}, {0, 0, 1}}, ids.steel, {}, "plate");
  dem::Material tube_steel = steel_material();
  tube_steel.name = "tube";
  const int tube_material = s.add_material(tube_steel);
  s.set_interaction(ids.soil, tube_material, smooth_wall(p, f, R));
  const double rc = f.repose_cylinder_radius_m, h = f.repose_fill_height_m;
  // Tall enough to hold the loose fill (random placement packs at about half the settled density).
  const int cyl = s.add_mesh(tube(rc, 0.0, 2.5 * h, 48), tube_material, {}, "cylinder");

  FactorySpec fs;
  const double rb = bounding_radius_m(f, R);
  const double max_scale = f.size.kind == SizeKind::fixed ? f.size.scale : f.size.max_scale;
  const double inner = rc - rb * max_scale;
  fs.region = {{-inner, -inner, rb * max_scale}, {inner, inner, 2.4 * h}, true};
  const double particle_volume = f.spheres_per_particle == 1 ? 4.0 / 3.0 * std::numbers::pi * R * R * R
                                                             : thesis_clump(R, 1, 1818).volume_m3;
  // Settled at a solid fraction of about 0.58 (random loose packing of spheres).
  fs.count = f.repose_particles > 0 ? f.repose_particles
                                    : static_cast<long>(std::numbers::pi * rc * rc * h * 0.58 / particle_volume);
  fs.size = f.size;
  fs.bounding_radius_m = rb;
  fs.attempts = 50;
  fs.seed = seed;
  ParticleFactory factory(fs);
  for (const Placement& pl : factory.place_due(0)) add_particle(s, f, R, ids.soil, pl);
  s.set_time_step(f.time_step_fraction * s.rayleigh_time_step());

  HeapRun run;
  run.heap.seed = seed;
  run.heap.particles = static_cast<long>(s.body_count());
  const double lift_time = 1.3 * h / f.repose_lift_speed_m_per_s;  // until the tube clears the settled fill
  // With the rest rule the settle may run to its cap: progress counts to that.
  const double total = f.repose_settle_time_s + lift_time +
                       (f.repose_rest_sink_m_per_s > 0 ? f.repose_max_settle_time_s : f.repose_settle_time_s);
  std::optional<dem::io::FrameWriter> frames;
  if (vtk_dir) frames.emplace(*vtk_dir);
  const long frame_every = std::max(1L, static_cast<long>(0.05 / s.time_step_s()));
  auto advance = [&](double seconds) {
    const long steps = static_cast<long>(std::ceil(seconds / s.time_step_s()));
    for (long done = 0; done < steps; done += frame_every) {
      s.run(std::min(frame_every, steps - done));
      run.sphere_steps += static_cast<long>(s.sphere_count()) * std::min(frame_every, steps - done);
      if (frames) frames->write(s);
      if (progress) progress(std::min(1.0, s.time_s() / total));
    }
  };
  advance(f.repose_settle_time_s);
  s.set_motion(cyl, {.velocity = dem::Vec3(0, 0, f.repose_lift_speed_m_per_s)});
  advance(lift_time);
  s.set_motion(cyl, {});
  advance(f.repose_settle_time_s);
  run.heap.settle_after_lift_s = f.repose_settle_time_s;
  // A cohesive column slumps slowly: the thesis-fidelity fill was still sinking 0.3 s after the
  // lift (its mean height falling 1.6 mm/s at Table 5.10's set, 11 mm/s at mu_s 0.2; docs/studies/2026-12-12-thesis-repose-heap-and-time-step.md), so
  // its "angle" was a moment of the collapse. Settle on until the heap is at rest.
  auto mean_height_m = [&] {
    double z = 0;
    for (const auto& x : s.sphere_positions()) z += x.z();
    return z / static_cast<double>(s.sphere_count());
  };
  if (f.repose_rest_sink_m_per_s > 0) {
    constexpr double kWindow_s = 0.1;
    bool at_rest = false;
    for (double z0 = mean_height_m(); !at_rest && run.heap.settle_after_lift_s + kWindow_s <= f.repose_max_settle_time_s + 1e-9;) {
      advance(kWindow_s);
      run.heap.settle_after_lift_s += kWindow_s;
      const double z1 = mean_height_m();
      run.heap.sink_m_per_s = (z0 - z1) / kWindow_s;
      z0 = z1;
      at_rest = run.heap.sink_m_per_s < f.repose_rest_sink_m_per_s;
    }
    run.heap.moving = !at_rest;
  }

  const auto pos = s.sphere_positions();
  const auto rad = s.sphere_radii();
  // Particles the lifted tube carried up are not part of the heap.
  std::vector<Eigen::Vector3d> c;
  std::vector<double> radii;
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (pos[i].z() < 1.2 * h) c.push_back(pos[i]), radii.push_back(rad[i]);
  run.heap.carried = static_cast<long>(pos.size() - c.size());
  // The flank from the toe: a cohesive fill slumps into a flat-topped heap, and its plateau (and
  // the small central cells, whose top is a sphere or two below it) read the height band's angle
  // low: 17-22 deg against 26-30 from the toe on the same eight Table 5.10 heaps (docs/studies/2026-12-12-fast-repose-calibration.md).
  const HeapAngleOptions ho{.flank = Flank::from_toe, .base_z_m = 0, .apex_xy = Eigen::Vector2d(0, 0)};
  try {
    run.heap.angle = measure_heap_angle(c, radii, ho);
    // A layer a few spheres deep has no flank to fit either, but it spread rather than stood.
    double mean_radius = 0;
    for (double x : radii) mean_radius += x;
    mean_radius /= static_cast<double>(radii.size());
    run.heap.standing = 2 * run.heap.angle.fitted_azimuths < ho.azimuths && run.heap.angle.height_m > 4 * mean_radius;
  } catch (const std::invalid_argument&) {
    run.heap.standing = true;  // no flank anywhere: nothing slumped
  }
  run.heap.angle_deg = run.heap.standing || run.heap.moving ? 90.0 : run.heap.angle.mean_deg;
  run.simulated_s = s.time_s();
  return run;
}

}  // namespace

namespace {

void check_repose(const Fidelity& f) {
  if (f.repose_repeats < 1) throw std::invalid_argument("repose_repeats must be at least 1");
  if (f.repose_rest_sink_m_per_s > 0 && f.repose_max_settle_time_s < f.repose_settle_time_s + 0.1)
    throw std::invalid_argument("repose_max_settle_time_s must leave at least one 0.1 s window past repose_settle_time_s");
}

}  // namespace

ReposeHeapRun run_repose_heap(const Fidelity& f, const ContactParameters& p, const ReposeOptions& o, int k) {
  check_repose(f);
  const int n = f.repose_repeats;
  if (k < 0 || k >= n) throw std::invalid_argument("no heap " + std::to_string(k) + " in a set of " + std::to_string(n));
  std::optional<std::filesystem::path> dir = o.vtk_dir;
  if (dir && n > 1) *dir /= "heap_" + std::to_string(k + 1);
  std::function<void(double)> progress;
  if (o.progress) progress = [&, k](double done) { o.progress((k + done) / n); };
  return run_one_heap(f, p, o.seed + static_cast<std::uint64_t>(k), o.threads, dir, progress);
}

ReposeResult repose_result(const Fidelity& f, const std::vector<ReposeHeapRun>& heaps) {
  check_repose(f);
  const int n = f.repose_repeats;
  if (static_cast<int>(heaps.size()) != n)
    throw std::invalid_argument("a repose set of " + std::to_string(n) + " heaps, given " + std::to_string(heaps.size()));
  ReposeResult r;
  for (const ReposeHeapRun& h : heaps) {
    r.heaps.push_back(h.heap);
    r.sphere_steps += h.sphere_steps;
    r.simulated_s += h.simulated_s;
  }
  for (const ReposeHeap& h : r.heaps) r.mean_deg += h.angle_deg;
  r.mean_deg /= n;
  if (std::any_of(r.heaps.begin(), r.heaps.end(), [](const ReposeHeap& h) { return h.standing || h.moving; })) {
    // Sticky (Appendix C's word): averaging a standing column's 90 deg with slumped heaps would
    // give an angle no heap had, which a calibration could then meet.
    r.standing = true;
    r.mean_deg = 90;
  } else if (n > 1) {
    double ss = 0;
    for (const ReposeHeap& h : r.heaps) ss += (h.angle_deg - r.mean_deg) * (h.angle_deg - r.mean_deg);
    r.standard_error_deg = std::sqrt(ss / (n - 1) / n);
  }
  return r;
}

ReposeResult run_repose(const Fidelity& f, const ContactParameters& p, const ReposeOptions& o) {
  check_repose(f);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ReposeHeapRun> heaps;
  for (int k = 0; k < f.repose_repeats; ++k) heaps.push_back(run_repose_heap(f, p, o, k));
  ReposeResult r = repose_result(f, heaps);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace draftlab::scenario

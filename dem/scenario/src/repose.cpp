#include "draftlab/scenario/repose.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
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

}  // namespace

ReposeResult run_repose(const Fidelity& f, const ContactParameters& p, const ReposeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const double R = f.repose_particle_radius_m;
  SoilIds ids;
  dem::System s = make_soil_system(p, f, R, ids, o.threads);
  s.add_plane({{0, 0, 0}, {0, 0, 1}}, ids.steel, {}, "plate");
  const double rc = f.repose_cylinder_radius_m, h = f.repose_fill_height_m;
  // Tall enough to hold the loose fill (random placement packs at about half the settled density).
  const int cyl = s.add_mesh(tube(rc, 0.0, 2.5 * h, 48), ids.steel, {}, "cylinder");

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
  fs.seed = o.seed;
  ParticleFactory factory(fs);
  for (const Placement& pl : factory.place_due(0)) add_particle(s, f, R, ids.soil, pl);
  s.set_time_step(f.time_step_fraction * s.rayleigh_time_step());

  ReposeResult r;
  r.particles = static_cast<long>(s.body_count());
  const double lift_time = 1.3 * h / f.repose_lift_speed_m_per_s;  // until the tube clears the settled fill
  const double total = 2 * f.repose_settle_time_s + lift_time;
  std::optional<dem::io::FrameWriter> frames;
  if (o.vtk_dir) frames.emplace(*o.vtk_dir);
  const long frame_every = std::max(1L, static_cast<long>(0.05 / s.time_step_s()));
  auto advance = [&](double seconds) {
    const long steps = static_cast<long>(std::ceil(seconds / s.time_step_s()));
    const long chunk = frame_every;
    for (long done = 0; done < steps; done += chunk) {
      s.run(std::min(chunk, steps - done));
      r.sphere_steps += static_cast<long>(s.sphere_count()) * std::min(chunk, steps - done);
      if (frames) frames->write(s);
      if (o.progress) o.progress(std::min(1.0, s.time_s() / total));
    }
  };
  advance(f.repose_settle_time_s);
  s.set_motion(cyl, {.velocity = dem::Vec3(0, 0, f.repose_lift_speed_m_per_s)});
  advance(lift_time);
  s.set_motion(cyl, {});
  advance(f.repose_settle_time_s);

  const auto pos = s.sphere_positions();
  const auto rad = s.sphere_radii();
  // Particles the lifted tube carried up (cohesion to the steel) are not part of the heap.
  std::vector<Eigen::Vector3d> c;
  std::vector<double> radii;
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (pos[i].z() < 1.2 * h) c.push_back(pos[i]), radii.push_back(rad[i]);
  r.angle = measure_heap_angle(c, radii, {.base_z_m = 0, .apex_xy = Eigen::Vector2d(0, 0)});
  r.simulated_s = s.time_s();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace draftlab::scenario

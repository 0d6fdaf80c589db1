// How far two runs of one mixed system drift apart (docs/studies/2026-12-22-jkr-solve.md):
// bit_probe.cpp's system (JKR, SJKR, clumps, a moving mesh) on one thread, every body's position
// printed every 250 steps for 10,000 steps. PERTURB=1 moves the mesh's speed by one unit in the
// last place. Build against two trees (or run with and without PERTURB) and compare the columns.
//   g++ -std=c++20 -O2 -fopenmp -Idem/engine/include -Icore/include -I/usr/include/eigen3
//       bench/dem/divergence_probe.cpp build/dem/engine/libdraftlab_dem.a build/core/libdraftlab_core.a -o
//       dprobe
//   ./dprobe > a.txt; PERTURB=1 ./dprobe > b.txt     (columns: block, body, x, y, z)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "draftlab/dem/clump.hpp"
#include "draftlab/dem/system.hpp"
using namespace draftlab::dem;
int main() {
  Settings st;
  st.threads = 1;
  System s(st);
  int soil = s.add_material({"soil", 1e7, 0.25, 1818});
  int clay = s.add_material({"clay", 5e6, 0.3, 1500});
  int steel = s.add_material({"steel", 7e10, 0.3, 7850});
  s.set_interaction(soil, soil,
                    {.restitution = 0.3,
                     .static_friction = 0.4,
                     .rolling_friction = 0.05,
                     .surface_energy_J_per_m2 = 5.0,
                     .rolling = Rolling::constant_torque,
                     .normal = NormalLaw::jkr});
  s.set_interaction(clay, clay,
                    {.restitution = 0.2,
                     .static_friction = 0.5,
                     .rolling_friction = 0.06,
                     .cohesion = Cohesion::sjkr,
                     .cohesion_energy_density_J_per_m3 = 5e4,
                     .rolling = Rolling::epsd2});
  s.set_interaction(soil, clay, {.restitution = 0.4, .static_friction = 0.3});
  s.set_interaction(soil, steel,
                    {.restitution = 0.3,
                     .static_friction = 0.4,
                     .surface_energy_J_per_m2 = 3.0,
                     .normal = NormalLaw::jkr});
  s.set_interaction(clay, steel,
                    {.restitution = 0.3,
                     .static_friction = 0.4,
                     .rolling_friction = 0.05,
                     .cohesion = Cohesion::sjkr,
                     .cohesion_energy_density_J_per_m3 = 2e4,
                     .rolling = Rolling::epsd2});
  s.set_interaction(steel, steel, {});
  s.add_box({-0.05, -0.03, 0}, {0.05, 0.03, 0.2}, steel, true);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto clump = make_clump({{{-0.002, 0, 0}, 0.003}, {{0.002, 0, 0}, 0.003}}, 1818);
  int n = 0;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 8; ++i) {
        Vec3 p(-0.042 + i * 0.0115 + 0.0005 * u(rng), -0.023 + j * 0.0115, 0.006 + k * 0.0115);
        if (n % 7 == 3)
          s.add_clump(clump, p, Quat(Eigen::AngleAxisd(u(rng), Vec3::UnitZ())), soil);
        else
          s.add_sphere(p, 0.0035 + 0.0003 * u(rng), n % 2 ? soil : clay, Vec3(0.1 * u(rng), 0.1 * u(rng), 0));
        ++n;
      }
  TriangleMesh m;
  m.vertices = {{-0.0487, -0.02, 0.0}, {-0.0487, 0.02, 0.0}, {-0.0487, 0.0, 0.12}, {-0.0487, -0.02, 0.1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  Motion mo;
  mo.velocity = Vec3(getenv("PERTURB") ? std::nextafter(0.05, 1.0) : 0.05, 0, 0);
  s.add_mesh(m, steel, mo, "tine");
  s.set_time_step(0.2 * s.rayleigh_time_step());
  for (int k = 0; k < 40; ++k) {
    s.run(250);
    for (auto& x : s.bodies())
      std::printf("%d %u %.17g %.17g %.17g\n", k, x.id, x.position.x(), x.position.y(), x.position.z());
  }
}

// Bit-identity probe of the DEM engine (docs/studies/2026-12-21-dem-contact-seam-cost.md): a mixed
// system run N steps, checkpointed and restarted, every state printed in hex; diff two builds' output.
// From the repository root, after a build:
//   g++ -std=c++20 -O2 -fopenmp -Idem/engine/include -Icore/include -I/usr/include/eigen3
//       bench/dem/bit_probe.cpp build/dem/engine/libdraftlab_dem.a build/core/libdraftlab_core.a -o probe
//   ./probe 6000 > out.txt
#include <cstdio>
#include <cstdlib>
#include <random>
#include "draftlab/dem/system.hpp"
#include "draftlab/dem/clump.hpp"
using namespace draftlab::dem;
int main(int argc, char** argv) {
  Settings st; st.threads = 2;
  System s(st);
  int soil = s.add_material({"soil", 1e7, 0.25, 1818});
  int clay = s.add_material({"clay", 5e6, 0.3, 1500});
  int steel = s.add_material({"steel", 7e10, 0.3, 7850});
  s.set_interaction(soil, soil, {.restitution = 0.3, .static_friction = 0.4, .rolling_friction = 0.05, .surface_energy_J_per_m2 = 5.0, .rolling = Rolling::constant_torque, .normal = NormalLaw::jkr});
  s.set_interaction(clay, clay, {.restitution = 0.2, .static_friction = 0.5, .rolling_friction = 0.06, .cohesion = Cohesion::sjkr, .cohesion_energy_density_J_per_m3 = 5e4, .rolling = Rolling::epsd2});
  s.set_interaction(soil, clay, {.restitution = 0.4, .static_friction = 0.3});
  s.set_interaction(soil, steel, {.restitution = 0.3, .static_friction = 0.4, .surface_energy_J_per_m2 = 3.0, .normal = NormalLaw::jkr});
  s.set_interaction(clay, steel, {.restitution = 0.3, .static_friction = 0.4, .rolling_friction = 0.05, .cohesion = Cohesion::sjkr, .cohesion_energy_density_J_per_m3 = 2e4, .rolling = Rolling::epsd2});
  s.set_interaction(steel, steel, {});
  s.add_box({-0.05, -0.03, 0}, {0.05, 0.03, 0.2}, steel, true);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto clump = make_clump({{{-0.002, 0, 0}, 0.003}, {{0.002, 0, 0}, 0.003}}, 1818);
  int n = 0;
  for (int k = 0; k < 10; ++k) for (int j = 0; j < 5; ++j) for (int i = 0; i < 8; ++i) {
    Vec3 p(-0.042 + i * 0.0115 + 0.0005 * u(rng), -0.023 + j * 0.0115, 0.006 + k * 0.0115);
    if (n % 7 == 3) s.add_clump(clump, p, Quat(Eigen::AngleAxisd(u(rng), Vec3::UnitZ())), soil);
    else s.add_sphere(p, 0.0035 + 0.0003 * u(rng), n % 2 ? soil : clay, Vec3(0.1*u(rng), 0.1*u(rng), 0));
    ++n;
  }
  TriangleMesh m; m.vertices = {{-0.0487, -0.02, 0.0}, {-0.0487, 0.02, 0.0}, {-0.0487, 0.0, 0.12}, {-0.0487, -0.02, 0.1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  Motion mo; mo.velocity = Vec3(0.05, 0, 0);
  s.add_mesh(m, steel, mo, "tine");
  s.set_time_step(0.2 * s.rayleigh_time_step());
  long steps = argc > 1 ? atol(argv[1]) : 4000;
  s.run(steps);
  auto b = s.bodies();
  for (auto& x : b) std::printf("%u %a %a %a %a %a %a %a %a %a\n", x.id, x.position.x(), x.position.y(), x.position.z(), x.velocity.x(), x.velocity.y(), x.velocity.z(), x.angular_velocity.x(), x.angular_velocity.y(), x.angular_velocity.z());
  for (int f = 0; f < (int)s.surface_count(); ++f) { auto& l = s.surface_load(f); std::printf("S%d %a %a %a %d\n", f, l.force.x(), l.force.y(), l.force.z(), l.contacts); }
  std::printf("contacts %zu %zu rebuilds %zu\n", s.contact_count(), s.surface_contact_count(), s.neighbour_rebuilds());
  s.write_checkpoint("probe.dlckpt");
  System r = System::read_checkpoint("probe.dlckpt");
  r.run(200);
  for (auto& x : r.bodies()) std::printf("R %u %a %a %a\n", x.id, x.position.x(), x.position.y(), x.position.z());
}

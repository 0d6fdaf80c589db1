// step_probe [radius_mm=12.5]
//
// The soil's single contacts (the `check` preset's: Table 5.10, JKR at the preset's scaled surface
// energy, soil on steel as soil on soil) against the time step, at the steps the tillage bin takes
// under keep_step_stable (about 4e-5 s at 0.7 of the contacts' stable step, halved three times):
//   pair: two spheres meeting head-on at 5 m/s (at 2 m/s JKR holds them) without gravity: the ratio of the
//   speeds after and
//         before (Hertz-Mindlin damping gives e = 0.2 for a Hertz contact at any speed; JKR's
//         adhesion takes some of it, so JKR's figure is compared across steps, not with 0.2);
//   roll:  a sphere rolling at 0.2 m/s on a steel floor under gravity, stopped by the constant
//         rolling torque mu_r Fn R: it rolls v^2 / (2 a), a = mu_r g / 1.4 (a rolling sphere's
//         inertia about its contact point, 7/5 m R^2), when Fn is its weight (JKR's net force
//         at rest, the adhesion balanced by the Hertz part);
//   slide: the same sphere sent sliding at 0.2 m/s with no spin: it grips (JKR's friction sees the
//         Hertz part, 20 times the weight here) and rolls on at 5/7 of the speed (its angular
//         momentum about the contact point kept), so it rolls 0.7 (5/7 v)^2 / (mu_r g) in all.
// Prints one line per probe and step: any figure that moves with the step at these steps points
// at a per-step error in the contact law.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/soil.hpp"
#include "key_value_args.hpp"

using namespace draftlab;
using namespace draftlab::scenario;

namespace {

struct Setup {
  dem::System s;
  SoilIds ids;
};

Setup make(const Fidelity& f, double R, bool gravity) {
  Setup u{make_soil_system(ContactParameters{}, f, R, u.ids, 1), {}};
  if (!gravity) u.s.set_gravity(dem::Vec3::Zero());
  return u;
}

double pair_restitution(const Fidelity& f, double R, double dt) {
  Setup u = make(f, R, false);
  const dem::BodyId a = u.s.add_sphere({-R - 1e-5, 0, 0}, R, u.ids.soil, {2.5, 0, 0});
  const dem::BodyId b = u.s.add_sphere({R + 1e-5, 0, 0}, R, u.ids.soil, {-2.5, 0, 0});
  u.s.set_time_step(dt);
  bool touched = false;
  // Apart, or stuck (JKR holds a slow pair): 20 ms is ten Hertz contact times at this speed.
  for (double t = 0; t < 0.02; t += dt) {
    u.s.step();
    if (u.s.contact_count() > 0)
      touched = true;
    else if (touched)
      break;
  }
  return (u.s.velocity(b).x() - u.s.velocity(a).x()) / 5.0;
}

struct Rolled {
  double distance_m;
  double final_speed_m_per_s;  // when the spin first matches the speed (slide), else 0
};

// A sphere resting on the floor (settled 0.05 s), then given v (and the rolling spin when `roll`).
Rolled roll_or_slide(const Fidelity& f, double R, double dt, bool roll) {
  Setup u = make(f, R, true);
  u.s.add_plane({{0, 0, 0}, {0, 0, 1}}, u.ids.steel, {}, "floor");
  const dem::BodyId b = u.s.add_sphere({0, 0, R}, R, u.ids.soil);
  u.s.set_time_step(dt);
  for (double t = 0; t < 0.05; t += dt) u.s.step();
  // Restarted with the velocity: a fresh system at the settled height and the contact's state.
  const double z = u.s.position(b).z();
  Setup w = make(f, R, true);
  w.s.add_plane({{0, 0, 0}, {0, 0, 1}}, w.ids.steel, {}, "floor");
  const double v0 = 0.2;
  const dem::BodyId c = w.s.add_sphere({0, 0, z}, R, w.ids.soil, {v0, 0, 0},
                                       roll ? dem::Vec3(0, v0 / R, 0) : dem::Vec3::Zero());
  w.s.set_time_step(dt);
  Rolled out{0, 0};
  // Rolling stops within 0.5 s (v0 / a); a sphere that does not is reported where it is at 1 s.
  for (double t = 0; t < 1.0; t += dt) {
    w.s.step();
    const double v = w.s.velocity(c).x(), spin = w.s.angular_velocity(c).y() * R;
    if (!roll && out.final_speed_m_per_s == 0 && spin >= v) out.final_speed_m_per_s = v;
    if (v <= 1e-4 * v0) break;
  }
  out.distance_m = w.s.position(c).x();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return draftlab::bench::run_probe("step_probe", argc, argv, {"radius_mm"}, [](const auto& a) {
    const Fidelity f = fidelity_preset("check");
    const double R = draftlab::bench::number(a, "radius_mm", f.particle_radius_m * 1000) / 1000;
    const double g = 9.81, mu_r = ContactParameters{}.rolling_friction, v0 = 0.2;
    std::printf("radius %.4g m; rolling distance if Fn = m g: %.6g m; launched sliding: %.6g m\n", R,
                0.7 * v0 * v0 / (mu_r * g), 0.7 * (5.0 / 7.0 * v0) * (5.0 / 7.0 * v0) / (mu_r * g));
    std::printf("dt_s,pair_restitution,roll_distance_m,slide_first_rolling_speed_m_per_s,slide_distance_m\n");
    for (double dt : {4e-5, 2e-5, 1e-5, 5e-6, 2.5e-6}) {
      const double e = pair_restitution(f, R, dt);
      const Rolled r = roll_or_slide(f, R, dt, true), s = roll_or_slide(f, R, dt, false);
      std::printf("%.3g,%.6f,%.6f,%.6f,%.6f\n", dt, e, r.distance_m, s.final_speed_m_per_s, s.distance_m);
    }
  });
}

#include "draftlab/scenario/soil.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "draftlab/core/error.hpp"
#include "draftlab/dem/scaling.hpp"

namespace draftlab::scenario {
namespace {

// Lens of two spheres of radius R whose centres are s apart (s < 2R).
double lens_volume(double R, double s) { return std::numbers::pi * (4 * R + s) * (2 * R - s) * (2 * R - s) / 12; }

// Three equal spheres in a line at spacing d (d < R): by inclusion-exclusion the union is
// 3 V - 2 lens(d), since the outer pair's lens lies inside the middle sphere.
double line_union_volume(double R, double d) {
  return 3 * 4.0 / 3.0 * std::numbers::pi * R * R * R - 2 * lens_volume(R, d);
}

constexpr double kThesisRadius = 0.004;
constexpr double kThesisClumpVolume = 2.83314e-7;  // Table 5.6

}  // namespace

dem::Material soil_material(double density_kg_per_m3) { return {"soil", 1e7, 0.25, density_kg_per_m3}; }
dem::Material steel_material() { return {"steel", 7e10, 0.3, 7850}; }

dem::Interaction soil_interaction(const ContactParameters& p, const Fidelity& f, double particle_radius_m) {
  if (f.scaled_from_radius_m > 0) {
    // The interaction at the calibration's particles, then carried to these (radius for radius).
    Fidelity calibrated = f;
    calibrated.scaled_from_radius_m = 0;
    const double r0 = particle_radius_m * f.scaled_from_radius_m / f.particle_radius_m;
    return dem::scale_interaction(soil_interaction(p, calibrated, r0), 2 * r0, 2 * particle_radius_m);
  }
  dem::Interaction in;
  in.restitution = p.restitution;
  in.static_friction = p.static_friction;
  in.rolling_friction = p.rolling_friction;
  in.rolling = dem::Rolling::constant_torque;
  if (p.surface_energy_J_per_m2 > 0) in.normal = dem::NormalLaw::jkr;
  const double k = particle_radius_m / kThesisRadius;
  in.surface_energy_J_per_m2 = p.surface_energy_J_per_m2 * (f.scale_surface_energy ? k * k : 1.0);
  if (p.normal_law == "eepa") {
    in.normal = dem::NormalLaw::eepa;
    in.cohesion = dem::Cohesion::none;
    in.surface_energy_J_per_m2 = 0;
    in.eepa = {.loading_stiffness = 0, .plasticity_ratio = p.eepa_plasticity_ratio,
               .adhesive_stiffness = p.eepa_adhesive_stiffness, .constant_pull_off_N = p.eepa_constant_pull_off_N,
               .exponent = 1.5, .adhesion_exponent = 1.5};
  }
  return in;
}

dem::System make_soil_system(const ContactParameters& p, const Fidelity& f, double particle_radius_m,
                             SoilIds& ids, int threads) {
  dem::Settings st;
  st.gravity = dem::Vec3(0, 0, -9.81);
  st.threads = threads;
  st.overlap_limit = f.overlap_limit;
  st.max_rayleigh_fraction = f.max_rayleigh_fraction;
  dem::System s(st);
  ids.soil = s.add_material(soil_material(f.particle_density_kg_per_m3));
  ids.steel = s.add_material(steel_material());
  const dem::Interaction in = soil_interaction(p, f, particle_radius_m);
  s.set_interaction(ids.soil, ids.soil, in);
  s.set_interaction(ids.soil, ids.steel, in);
  dem::Interaction steel = in;
  steel.cohesion = dem::Cohesion::none;
  steel.surface_energy_J_per_m2 = 0;
  steel.normal = dem::NormalLaw::hertz;
  s.set_interaction(ids.steel, ids.steel, steel);
  return s;
}

int add_layer_soil(dem::System& s, const ContactParameters& p, const Fidelity& f, double particle_radius_m,
                   const SoilIds& ids) {
  dem::Material m = soil_material(f.particle_density_kg_per_m3);
  m.name = "soil_layer";
  const int layer = s.add_material(m);
  // With every other material (floor, walls) as the soil; with the soil and itself, stronger.
  for (int other = 0; other < layer; ++other)
    if (const auto in = s.interaction(ids.soil, other); in && other != ids.soil) s.set_interaction(layer, other, *in);
  ContactParameters stronger = p;
  stronger.surface_energy_J_per_m2 *= f.layer_surface_energy_ratio;
  const dem::Interaction in = soil_interaction(stronger, f, particle_radius_m);
  s.set_interaction(layer, layer, in);
  s.set_interaction(ids.soil, layer, in);
  return layer;
}

int add_tine_material(dem::System& s, const ContactParameters& p, const Fidelity& f, double particle_radius_m,
                      const SoilIds& ids, int layer) {
  if (f.tool_surface_energy_J_per_m2 < 0) return ids.steel;
  dem::Material m = steel_material();
  m.name = "tine";
  const int tine = s.add_material(m);
  dem::Interaction in = soil_interaction(p, f, particle_radius_m);
  in.surface_energy_J_per_m2 = f.tool_surface_energy_J_per_m2;  // at the particles' size, not scaled again
  // The tine's adhesion is JKR's surface energy; an EEPA soil carries its own adhesion and takes none beside it.
  if (in.normal == dem::NormalLaw::eepa && in.surface_energy_J_per_m2 > 0)
    throw InputError({.field = "tool_adhesion"}, "EEPA carries its own adhesion: a tine surface energy cannot be set beside it");
  in.normal = in.surface_energy_J_per_m2 > 0 ? dem::NormalLaw::jkr
              : in.normal == dem::NormalLaw::jkr ? dem::NormalLaw::hertz : in.normal;
  s.set_interaction(ids.soil, tine, in);
  if (layer >= 0) s.set_interaction(layer, tine, in);
  dem::Interaction steel = in;
  steel.cohesion = dem::Cohesion::none;
  steel.surface_energy_J_per_m2 = 0;
  s.set_interaction(ids.steel, tine, steel);
  s.set_interaction(tine, tine, steel);
  return tine;
}

double tool_surface_energy_for_adhesion_J_per_m2(double adhesion_kPa, const Fidelity& f, const ContactParameters& p) {
  constexpr double kCoverage = 0.547;  // jamming limit of random sequential adsorption of disks
  const double mu = p.static_friction;
  if (!(adhesion_kPa >= 0) || !(mu > 0))
    throw std::invalid_argument("tool adhesion needs adhesion_kPa >= 0 and a soil with static friction > 0");
  return adhesion_kPa * 1e3 * f.particle_radius_m / (1.5 * kCoverage * mu);
}

dem::ClumpTemplate thesis_clump(double sphere_radius_m, double scale, double density_kg_per_m3) {
  // Spacing by bisection on the union volume, at the thesis's 4 mm, then scaled with the radius.
  double lo = 0, hi = kThesisRadius;
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (line_union_volume(kThesisRadius, mid) < kThesisClumpVolume ? lo : hi) = mid;
  }
  const double k = sphere_radius_m / kThesisRadius * scale;
  const double d = (lo + hi) / 2 * k, R = kThesisRadius * k;
  dem::ClumpTemplate t = dem::make_clump({{{-d, 0, 0}, R}, {{0, 0, 0}, R}, {{d, 0, 0}, R}}, density_kg_per_m3,
                                         dem::ClumpMass::sum_of_spheres);
  // Mass and inertia of the union rather than the sum (EDEM's figure): scaled by their ratio.
  const double ratio = line_union_volume(R, d) / (3 * 4.0 / 3.0 * std::numbers::pi * R * R * R);
  t.mass_kg *= ratio;
  t.volume_m3 *= ratio;
  t.principal_inertia *= ratio;
  return t;
}

double bounding_radius_m(const Fidelity& f, double sphere_radius_m) {
  if (f.spheres_per_particle == 1) return sphere_radius_m;
  const dem::ClumpTemplate t = thesis_clump(sphere_radius_m, 1.0, soil_material().density_kg_per_m3);
  double r = 0;
  for (const auto& s : t.spheres) r = std::max(r, s.position.norm() + s.radius);
  return r;
}

dem::BodyId add_particle(dem::System& s, const Fidelity& f, double sphere_radius_m, int material,
                         const Placement& p) {
  if (f.spheres_per_particle == 1) return s.add_sphere(p.centre, sphere_radius_m * p.scale, material, p.velocity);
  return s.add_clump(thesis_clump(sphere_radius_m, p.scale, f.particle_density_kg_per_m3), p.centre,
                     p.orientation, material, p.velocity);
}

double bed_time_step_s(const Fidelity& f) {
  const double r_min = f.particle_radius_m * (f.size.kind == SizeKind::fixed ? f.size.scale : f.size.min_scale);
  return f.time_step_fraction * dem::rayleigh_time_step(r_min, soil_material(f.particle_density_kg_per_m3));
}

void keep_step_stable(dem::System& s, const Fidelity& f) {
  const double target = f.stable_step_fraction * s.contact_time_step_s(), dt = s.time_step_s();
  if (dt > 0.85 / 0.7 * target) s.set_time_step(target);
  else if (dt < 0.5 / 0.7 * target && dt < bed_time_step_s(f)) s.set_time_step(std::min(bed_time_step_s(f), target));
}

void StepLog::step(dem::System& s, const Fidelity& f) {
  keep_step_stable(s, f);
  const double dt = s.time_step_s();
  s.step();
  min_step_s = steps == 0 ? dt : std::min(min_step_s, dt);
  max_stability_ratio = std::max(max_stability_ratio, dt / s.contact_time_step_s());
  ++steps;
}

}  // namespace draftlab::scenario

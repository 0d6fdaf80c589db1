#pragma once
// The thesis's materials (Table 5.5) and the soil's contact model (Hertz-Mindlin with JKR
// cohesion and constant-torque rolling friction, EDEM's standard set) in a DEM system, and
// the soil particles of a fidelity preset.
#include "draftlab/dem/system.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/factory.hpp"
#include "draftlab/scenario/fidelity.hpp"

namespace draftlab::scenario {

struct SoilIds {
  int soil = -1;
  int steel = -1;
};

// Table 5.5: soil G 1e7 Pa, nu 0.25, 1818 kg/m3; steel G 7e10 Pa, nu 0.3, 7850 kg/m3. The
// particle density is a parameter (Fidelity::particle_density_kg_per_m3): the thesis's 1818 is its
// soil's dry density, not the density of a solid grain.
dem::Material soil_material(double density_kg_per_m3 = 1818);
dem::Material steel_material();

// The thesis calibrated soil on soil only; soil on steel takes the same coefficients (an
// assumption: EDEM needs the pair and the thesis does not print it).
dem::Interaction soil_interaction(const ContactParameters& p, const Fidelity& f, double particle_radius_m);

// A system with gravity -9.81 (Table 5.5) and the two materials and their three pairs.
dem::System make_soil_system(const ContactParameters& p, const Fidelity& f, double particle_radius_m,
                             SoilIds& ids, int threads = 0);

// The layered bed's lower soil (Fidelity::layer_*): a material of the soil's density whose bond
// with itself and with the soil above is layer_surface_energy_ratio times the soil's; its id.
int add_layer_soil(dem::System& s, const ContactParameters& p, const Fidelity& f, double particle_radius_m,
                   const SoilIds& ids);

// The tine's material: with Fidelity::tool_surface_energy_J_per_m2 >= 0, a steel whose contact
// with the soil (and the layer's soil, layer >= 0) has that surface energy and the soil's
// friction; otherwise the bin's steel.
int add_tine_material(dem::System& s, const ContactParameters& p, const Fidelity& f, double particle_radius_m,
                      const SoilIds& ids, int layer);

// An adhesion stress on the tool face (kPa, the loop's tool_adhesion) as the soil-tine JKR surface
// energy. A stated approximation: the face carries n = 0.547 / (pi R^2) particle contacts per m2
// (the jamming coverage of random disks, Feder 1980), each pulled on by JKR's 1.5 pi gamma R
// (sphere on plane), which friction mu_s turns into a shear stress: tau = 0.82 mu_s gamma / R.
double tool_surface_energy_for_adhesion_J_per_m2(double adhesion_kPa, const Fidelity& f, const ContactParameters& p);

// The thesis's particle (Table 5.6): three 4 mm spheres in a line, spaced so that their union
// holds 2.83314e-7 m3 as EDEM computed; scaled by `scale`. Mass from the union volume.
dem::ClumpTemplate thesis_clump(double sphere_radius_m, double scale, double density_kg_per_m3);

// The soil's step rule, for every loaded sample and bed (the lab's, the bin's fill and pass): under
// stress the Hertz contacts stiffen until the preset's step (a fraction of the Rayleigh step, which
// knows nothing of the stress) no longer holds the spheres' damped rotation stable; they spin up
// and a frictional packing shears like a frictionless one (docs/studies/2026-12-21-soil-lab-tests.md).
// Called before each step: when the step exceeds 85/70 of Fidelity::stable_step_fraction of the
// contacts' stable step (dem::System::contact_time_step_s), it is lowered to that fraction of it;
// when it is below 50/70 of the fraction, raised to it, never above the preset's step (bed_time_step_s).
void keep_step_stable(dem::System& s, const Fidelity& f);

// A preset's longest time step (the lab's, the bed's and the pass's): its fraction of the smallest
// particle's Rayleigh step (Table 5.9).
double bed_time_step_s(const Fidelity& f);

// The steps a run took under keep_step_stable: how many, the shortest, and the largest ratio of a
// step to the stable step of the contacts it made (below 1: every step was stable).
struct StepLog {
  long steps = 0;
  double min_step_s = 0;
  double max_stability_ratio = 0;
  // One stable step of s (keep_step_stable, then the step), logged.
  void step(dem::System& s, const Fidelity& f);
};

// Radius of the sphere enclosing one particle of the preset at scale 1.
double bounding_radius_m(const Fidelity& f, double sphere_radius_m);

// Adds one particle of the preset (sphere or clump) at a placement.
dem::BodyId add_particle(dem::System& s, const Fidelity& f, double sphere_radius_m, int material,
                         const Placement& p);

}  // namespace draftlab::scenario

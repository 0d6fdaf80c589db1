#pragma once
// Fidelity presets of the DEM scenarios. `thesis` is the thesis's set-up (thesis 5.4, Tables
// 5.5-5.9: 400 x 200 x 500 mm bin, clumps of three 4 mm spheres scaled by the log-normal of
// Table 5.8, factory plate at 4000 particles/s and -20 m/s, step 20 % of Rayleigh). `fast` keeps
// the bin, the materials and the step rule but uses single spheres of 12.5 mm, so a bed holds a
// few thousand particles and a treatment runs in seconds: for tests and quick looks.
#include <string>
#include <vector>

#include "draftlab/scenario/factory.hpp"

namespace draftlab::scenario {

struct Fidelity {
  std::string name;
  // Particles.
  double particle_radius_m = 0.004;  // of one sphere (before scaling)
  int spheres_per_particle = 1;      // 1: a sphere; 3: the thesis's clump of three
  SizeDistribution size;             // radius scale
  // Of one particle (grain or aggregate), not of the bulk: the thesis's 1818 kg/m3 (Table 5.5) is
  // its soil's dry density, so a bed of such particles is lighter than the field's 1322.5 wet bulk.
  double particle_density_kg_per_m3 = 1818;
  // Surface energy is multiplied by (R / 4 mm)^2 so that the ratio of JKR pull-off (~R) to
  // weight (~R^3) stays the thesis's for coarser particles (the granular Bond number).
  bool scale_surface_energy = true;
  // 0: the contact parameters apply at these particles as the rule above makes them. > 0: they were
  // calibrated on spheres of this radius and are carried to particle_radius_m keeping the bulk
  // stresses (dem::scale_interaction: stiffness ~ d, adhesive force ~ d^2; Thakur et al. 2016),
  // as soiltest --particle-diameter-mm does to check a calibration at another particle size.
  double scaled_from_radius_m = 0;
  double time_step_fraction = 0.2;  // of the Rayleigh step (Table 5.9): the longest step
  // Each loaded step is kept near this fraction of the contacts' stable step (keep_step_stable).
  double stable_step_fraction = 0.7;
  // The engine aborts a run when an overlap exceeds this fraction of the smaller radius (its
  // guard against a blow-up; dem::Settings::overlap_limit).
  double overlap_limit = 0.25;
  // The engine refuses steps above this fraction of the Rayleigh step (for clumps of nearly
  // coincident spheres, of theirs divided by their contact frequency factor; dem::Settings).
  double max_rayleigh_fraction = 0.5;
  // Soil bin (the thesis's virtual box) and bed.
  double bin_length_m = 0.4;
  double bin_width_m = 0.2;
  double bin_height_m = 0.5;
  double bed_height_m = 0.495;       // the bed is skimmed flat at this height after settling
  double fill_rate_per_s = 0;        // 0: the whole fill placed at once in the bin and let fall
  double fill_velocity_m_per_s = 0;  // downwards, for a rate fill (Table 5.8: 20)
  // The solid fraction the fill is planned to settle at (with 8 % spare to skim): it sets how
  // many particles are made. A fill shot in fast packs denser than one let fall.
  double fill_solid_fraction = 0.58;
  double settle_time_s = 0.5;        // after the fill, before skimming
  double relax_time_s = 0.1;         // after skimming
  // Which bed of a soil (0, 1, ...): beds of one soil differ only in the factory's random seed.
  int bed_seed = 0;
  // The bin's walls. With frictionless walls the side, leading and far walls hold the soil with
  // no friction, rolling resistance or adhesion (the floor keeps the soil-steel interaction), so
  // they carry no shear and shape the answer less. With the symmetric half, only the half y >= 0
  // of a bin bin_width_m wide is simulated: the tine's mid-plane is a frictionless wall (the
  // standard DEM symmetry approximation: a mirror image would push back exactly normal to it),
  // the tine is cut there, and every force but the lateral is twice the half's.
  bool frictionless_walls = false;
  bool symmetric_half = false;
  // Beds per soil that every treatment is run on; the draft is their mean, with their spread.
  int beds = 1;
  // A layered bed (the loop's soil_layer put into the DEM): below layer_depth_m under the relaxed
  // surface the particles bond with layer_surface_energy_ratio times the soil's surface energy (a
  // pan or compacted subsoil taken as a stronger bond, not a denser packing). 0: one soil.
  double layer_depth_m = 0;
  double layer_surface_energy_ratio = 1;
  // Soil-tine adhesion (the loop's tool_adhesion put into the DEM): the JKR surface energy of the
  // soil-tine contact at the particles' size, J/m2. Negative: the soil's own, as the thesis's EDEM
  // (one interaction for soil-soil and soil-steel). The bin's walls and floor keep theirs.
  double tool_surface_energy_J_per_m2 = -1;
  // Tine run. The tine (thesis_tine): a raked blade of tine_blade_height_m (vertical) and a vertical
  // shank of tine_shank_height_m above it.
  double tine_thickness_m = 0.012;
  double tine_blade_height_m = 0.5;  // over the deepest depth (40 cm) and the soil heaped on it
  double tine_shank_height_m = 0.15;
  // Where the pass starts, from the bin's leading wall: the tine's tip (tine_start_whole_tool
  // false) or, with it true, where the working face leaves the soil's surface, so that the whole
  // tool in the soil is in the bin from the start.
  double tine_start_x_m = 0.07;
  bool tine_start_whole_tool = false;
  // The draft is the mean over a fixed stretch of the pass's travel, from measure_from to
  // measure_to (fractions of the travel); the steady-state detector's window is reported as a check.
  double measure_from_fraction = 0.0;
  double measure_to_fraction = 1.0;
  // The pass stops tine_stop_before_end_m + tine_stop_per_depth x depth short of the far wall:
  // nearer, the soil ahead jams against it.
  double tine_stop_before_end_m = 0.12;
  double tine_stop_per_depth = 0;
  double force_sample_interval_s = 0.002;
  // The steady window's drift allowance (SteadyStateOptions::drift_fraction): a window whose
  // first and last thirds differ by more than this fraction of its mean (and 4 standard errors)
  // is refused as still moving.
  double steady_drift_fraction = 0.05;
  // Angle of repose (lifted cylinder on a plane).
  double repose_particle_radius_m = 0.006;
  double repose_cylinder_radius_m = 0.05;
  double repose_fill_height_m = 0.12;
  double repose_lift_speed_m_per_s = 0.2;
  double repose_settle_time_s = 0.3;   // before the lift and again after it
  // Settling to rest after the lift: with a sink rate above 0, the heap settles on past
  // repose_settle_time_s, 0.1 s at a time, until its spheres' mean height sinks slower than this;
  // a heap still sinking after repose_max_settle_time_s is measured as `moving` (a column still
  // collapsing) and counts with the standing ones. 0: measure after repose_settle_time_s, at rest
  // or not.
  double repose_rest_sink_m_per_s = 0;
  double repose_max_settle_time_s = 0;
  long repose_particles = 0;           // 0: enough for the fill height
  // Heaps built (factory seeds seed, seed + 1, ...) and averaged for one angle: one heap's angle
  // scatters with where the particles happened to fall.
  int repose_repeats = 1;
};

// The width of bin simulated: half of bin_width_m with the symmetric half.
double simulated_width_m(const Fidelity& f);

// Throws InputError (field "--fidelity") for an unknown name.
Fidelity fidelity_preset(const std::string& name);
std::vector<std::string> fidelity_names();

// Every field as "name=value" text, for cache keys (a changed preset must not reuse results).
std::string describe(const Fidelity& f);
// Only the fields that make the bed (its checkpoint is shared by every tine setting).
std::string describe_bed(const Fidelity& f);

}  // namespace draftlab::scenario

#include "draftlab/scenario/fidelity.hpp"

#include <sstream>

#include "draftlab/core/error.hpp"
#include "draftlab/scenario/cache.hpp"

namespace draftlab::scenario {

std::vector<std::string> fidelity_names() { return {"check", "fast", "thesis"}; }

Fidelity fidelity_preset(const std::string& name) {
  Fidelity f;
  f.name = name;
  if (name == "fast") {
    f.particle_radius_m = 0.0125;
    f.spheres_per_particle = 1;
    f.size = {.kind = SizeKind::uniform, .min_scale = 0.9, .max_scale = 1.1};
    // The thesis's fill (Tables 5.7, 5.8): a plate at the bin's top making particles at a rate,
    // shot down at 20 m/s, at Table 5.7's 4000 per s per 400 x 200 mm of plate (here the simulated
    // bin's 1.6 x 0.3 m: 24,000/s). Let fall at once instead, the bed settled at 988 kg/m3; shot in,
    // at 1177, nearer the field's 1322.5 (Table 5.1), with 8,594 particles against 7,214 and 34-52 %
    // more draft (3 km/h, rake 45, 25 and 40 cm, the 1.2 x 0.2 m bin; docs/studies bed fill).
    f.fill_rate_per_s = 4000 / (0.4 * 0.2) * 1.6 * 0.3;
    f.fill_velocity_m_per_s = 20;
    f.fill_solid_fraction = 0.68;
    // The plate 10 cm above the skim height: at the bin's 0.5 m the shot-in fill piles up to the
    // plate (its placements fail there) before it reaches 0.495 m.
    f.bin_height_m = 0.6;
    f.settle_time_s = 0.5;
    f.relax_time_s = 0.1;
    // In 400 mm a 25 or 40 cm deep tine never reached a steady draft; in 800 mm a 40 cm one at 5
    // km/h still drifted (> 5 % across the window) at rakes 30 and 60, in 1000 mm at rake 75
    // (docs/studies 2026-12-12 convergence let-fall). The raked blade over the whole depth reaches back depth x cot(rake)
    // from the tip (0.69 m at rake 30, 40 cm), and the pass starts with all of it in the bin: 1.6 m
    // leaves that tine 0.52 m of travel.
    f.bin_length_m = 1.6;
    // 0.3 m wide with frictionless, non-adhesive walls: with walls of friction 0.4 the 0.2 m bin's
    // walls carried 12-32 % of the draft (0.2 against 0.4 m: 2.52 against 1.71 kN at 40 cm; docs/
    // studies convergence). Not the symmetric half: at these particles (the 5 cm tine two diameters
    // wide) the half bin drew 35 % more than the full one on the same treatment (219 against 162 N,
    // three beds each, sd 7 and 9 N, 0.6 x 0.3 m bin, rake 45, 10 cm; docs/studies 2026-12-21 tine geometry).
    f.bin_width_m = 0.3;
    f.symmetric_half = false;
    f.frictionless_walls = true;
    f.beds = 2;
    f.tine_start_whole_tool = true;
    // The second half of the travel, less the last 5 %: the draft rose along the first half of
    // every pass in the convergence study (docs/studies 2026-12-13 convergence shot-in).
    f.measure_from_fraction = 0.5;
    f.measure_to_fraction = 0.95;
    // Stop 12 cm + half a working depth short of the far wall (a 40 cm tine stopping 12 cm
    // short jammed the soil ahead against it).
    f.tine_stop_per_depth = 0.5;
    // A sphere shot in at 20 m/s onto one at rest overlaps it by up to 47 % of its radius (Hertz:
    // delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), m* = m / 2, R* = R / 2, E* = E / (2 (1 - nu^2)),
    // G = 10 MPa; the ratio is the same for any radius), less the damping; a 35 % guard stopped
    // the fill at 35.2 %. The thesis's EDEM has no such guard. (Under a 40 cm rake-75 tine single
    // contacts peak at 25-28 %, then come back down: a spike, not a blow-up, which runs away past
    // 100 %.)
    f.overlap_limit = 0.6;
    // In this narrow bin the soil a tine heaps ahead and beside it (side walls 7.5 cm away) still
    // grows through the pass, so its draft creeps up: measured from the window's first to its last
    // third at 5 km/h 11 % (rake 60, 25 cm), 13 % (rake 75, 40 cm, 1.0 m bin) and, after the
    // engine's mesh-contact change, 21 % (rake 45, 15 cm, where the heap is largest against the
    // draft), against the 5 % of a settled plateau. Accepted up to 25 % here: the draft is the
    // window's mean, a quasi-steady figure (docs/studies 2026-12-12 fast preset figures).
    f.steady_drift_fraction = 0.25;
    // A 10 cm tube (20 cm across) of 6 mm spheres, about 2,300 of them: in the 5 cm tube's 555
    // the heap's flank was 4-5 sphere diameters long and one heap's angle scattered by 5-13 deg
    // over its azimuths. Here one heap's mean angle scatters by 1.9 deg (sd) from seed to seed
    // (Table 5.10 set, 12 seeds), so four heaps give about 0.9 deg standard error (docs/studies
    // 2026-12-12 fast repose calibration).
    f.repose_cylinder_radius_m = 0.10;
    f.repose_repeats = 4;
    return f;
  }
  if (name == "check") {
    // `fast`'s particles, soil and pass rules in a bin cut to what a 15 cm tine needs (0.8 x 0.3 m,
    // the bed 0.25 m deep, one bed): a whole prediction in about a minute of CPU, to check an
    // install or a pipeline and for the test suite. Not converged: its drafts are not `fast`'s.
    f = fidelity_preset("fast");
    f.name = name;
    f.bin_length_m = 0.8;
    f.bin_height_m = 0.35;  // the plate 10 cm above the skim height, as `fast`
    f.bed_height_m = 0.25;
    f.fill_rate_per_s = 4000 / (0.4 * 0.2) * f.bin_length_m * f.bin_width_m;  // fast's rate per m2 of plate
    f.beds = 1;
    f.repose_cylinder_radius_m = 0.05;  // about 300 spheres of 6 mm: one heap in seconds
    f.repose_repeats = 1;
    // The measuring stretch of a 15 cm pass here is 5-6 particle diameters long, so the thirds the
    // drift check compares scatter widely: -32 % and +44 % on layered beds (rake 45, 15 cm,
    // docs/studies 2026-12-22 dem cost), 10 % on the plain one.
    f.steady_drift_fraction = 0.5;
    return f;
  }
  if (name == "thesis") {
    f.particle_radius_m = 0.004;
    f.spheres_per_particle = 3;
    // Table 5.8 as printed, read as the mean and sd of the radius scale; bounded to [0.5, 1.5]
    // (an assumption: unbounded, it puts 15 % of particles below 0.2, whose Rayleigh step would
    // set the whole run's time step).
    f.size = {.kind = SizeKind::log_normal, .min_scale = 0.5, .max_scale = 1.5, .mean = 0.7769, .sd = 1.82261};
    // A third of the thesis's 20 % of the smallest sphere's Rayleigh step (Table 5.9). A clump's
    // three spheres nearly coincide (their union is 1.06 sphere volumes, Table 5.6), so two clumps touch
    // through up to 3 x 3 sphere pairs: up to 9 times a sphere pair's stiffness on 1.06 times a
    // sphere's mass, a contact frequency up to 2.9 times a sphere's. At 20 % a settled bed of
    // 1,471 clumps never came to rest (median speed 7-10 mm/s, mean |omega| 8 rad/s, 0.6 s after
    // the drop; also with mu_r 0 or epsd2 rolling), at 10 % still 0.2-0.4 mm/s, at 6.67 % and 5 %
    // 0.04 and 0.03 mm/s, as single spheres of the same size at 20 % (0.02 mm/s); measured by
    // bench/scenario/settle_jitter (docs/studies 2026-12-12 thesis repose heap and time step). The engine now refuses 20 % for these
    // clumps (58 % of their own step); 6.67 % is 19 % of it.
    f.time_step_fraction = 0.2 / 3;
    f.fill_rate_per_s = 4000;        // Table 5.7
    f.fill_velocity_m_per_s = 20;    // Table 5.8
    // Shot in at 20 m/s a clump overlaps another by up to 47 % of its radius, as `fast`'s spheres
    // (the Hertz ratio is the same for any radius); a 25 % guard stopped a small thesis bed's
    // fill 9 ms in. The thesis's EDEM has no such guard.
    f.overlap_limit = 0.6;
    // Skimmed 5 cm below the bin's top, where the plate is: a fill that piles up to the plate
    // fails its placements there and never settles above 0.495 m. 5 cm over the deepest tine.
    f.bed_height_m = 0.45;
    f.fill_solid_fraction = 0.68;  // shot in, as `fast`'s bed (1177 kg/m3 of 1818)
    f.settle_time_s = 1.0;
    f.relax_time_s = 0.2;
    f.force_sample_interval_s = 0.001;
    f.repose_particle_radius_m = 0.004;
    f.repose_cylinder_radius_m = 0.05;
    f.repose_fill_height_m = 0.15;
    // Measured at rest, not 0.3 s after the lift: there the Table 5.10 heap's spheres' mean height
    // still fell 1.6 mm/s (at mu_s 0.2 11 mm/s and rising: a column still collapsing, read as 59
    // deg), and settling 1.15 s longer took its fitted angle from 45.4 to 40.9 deg. 0.5 mm/s is
    // about three times the rate of the `fast` heap that had come to rest (0.17 mm/s, seed 1,
    // docs/studies 2026-12-12 thesis repose heap and time step). The cap bounds a heap's cost (about
    // 1.5 times the fixed settle's); a heap still sinking then counts as sticky rather than giving
    // the angle of one moment of its slump.
    f.repose_rest_sink_m_per_s = 0.0005;
    f.repose_max_settle_time_s = 1.0;
    return f;
  }
  throw InputError({.field = "--fidelity"}, "unknown fidelity '" + name + "' (known: check, fast, thesis)");
}

double simulated_width_m(const Fidelity& f) { return f.symmetric_half ? f.bin_width_m / 2 : f.bin_width_m; }

std::string describe_bed(const Fidelity& f) {
  std::ostringstream o;
  auto n = [&](const char* k, double v) { o << k << "=" << key_number(v) << ";"; };
  o << "size=" << to_string(f.size) << ";";
  n("particle_radius_m", f.particle_radius_m);
  n("spheres_per_particle", f.spheres_per_particle);
  if (f.particle_density_kg_per_m3 != 1818) n("particle_density_kg_per_m3", f.particle_density_kg_per_m3);  // keys as before
  n("scale_surface_energy", f.scale_surface_energy);
  if (f.scaled_from_radius_m > 0) n("scaled_from_radius_m", f.scaled_from_radius_m);  // keys as before
  n("time_step_fraction", f.time_step_fraction);
  n("stable_step_fraction", f.stable_step_fraction);
  n("overlap_limit", f.overlap_limit);
  if (f.max_rayleigh_fraction != 0.5) n("max_rayleigh_fraction", f.max_rayleigh_fraction);  // keys as before
  n("bin_length_m", f.bin_length_m);
  n("bin_width_m", f.bin_width_m);
  n("bin_height_m", f.bin_height_m);
  n("bed_height_m", f.bed_height_m);
  n("fill_rate_per_s", f.fill_rate_per_s);
  n("fill_velocity_m_per_s", f.fill_velocity_m_per_s);
  // Only when changed, so the keys of beds planned at 0.58 are as before.
  if (f.fill_solid_fraction != 0.58) n("fill_solid_fraction", f.fill_solid_fraction);
  n("settle_time_s", f.settle_time_s);
  n("relax_time_s", f.relax_time_s);
  n("bed_seed", f.bed_seed);
  n("frictionless_walls", f.frictionless_walls);
  n("symmetric_half", f.symmetric_half);
  if (f.layer_depth_m > 0) {  // only when layered, so the keys of one-soil beds are as before
    n("layer_depth_m", f.layer_depth_m);
    n("layer_surface_energy_ratio", f.layer_surface_energy_ratio);
  }
  return o.str();
}

std::string describe(const Fidelity& f) {
  std::ostringstream o;
  auto n = [&](const char* k, double v) { o << k << "=" << key_number(v) << ";"; };
  // The bed's fields first, in describe_bed's order, so the text (and every cache key) is as before.
  o << "name=" << f.name << ";" << describe_bed(f);
  n("beds", f.beds);
  n("tine_thickness_m", f.tine_thickness_m);
  n("tine_blade_height_m", f.tine_blade_height_m);
  n("tine_shank_height_m", f.tine_shank_height_m);
  n("tine_start_x_m", f.tine_start_x_m);
  n("tine_start_whole_tool", f.tine_start_whole_tool);
  n("measure_from_fraction", f.measure_from_fraction);
  n("measure_to_fraction", f.measure_to_fraction);
  n("tine_stop_before_end_m", f.tine_stop_before_end_m);
  n("tine_stop_per_depth", f.tine_stop_per_depth);
  n("force_sample_interval_s", f.force_sample_interval_s);
  n("steady_drift_fraction", f.steady_drift_fraction);
  if (f.tool_surface_energy_J_per_m2 >= 0) n("tool_surface_energy_J_per_m2", f.tool_surface_energy_J_per_m2);
  n("repose_particle_radius_m", f.repose_particle_radius_m);
  n("repose_cylinder_radius_m", f.repose_cylinder_radius_m);
  n("repose_fill_height_m", f.repose_fill_height_m);
  n("repose_lift_speed_m_per_s", f.repose_lift_speed_m_per_s);
  n("repose_settle_time_s", f.repose_settle_time_s);
  n("repose_particles", static_cast<double>(f.repose_particles));
  n("repose_repeats", f.repose_repeats);
  // Only when set, so the keys of the presets without a rest rule (fast) are as before.
  if (f.repose_rest_sink_m_per_s > 0) {
    n("repose_rest_sink_m_per_s", f.repose_rest_sink_m_per_s);
    n("repose_max_settle_time_s", f.repose_max_settle_time_s);
  }
  return o.str();
}

}  // namespace draftlab::scenario

#pragma once
// A bed made the way field soil is: the particles rained in (the preset's factory: a plate shooting
// them down at a rate, or a loose column let fall), then compressed by a platen (a plane pressing
// down at a controlled speed) to a target bulk density or pre-consolidation stress, and unloaded.
// The density target is met after the unloading: the platen compresses to a density, lifts off,
// the rebound is measured and the next cycle compresses further by the ratio still missing.
// Used by the virtual lab tests (soil_lab.hpp) for their samples, and available for a bin.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "draftlab/dem/system.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/fidelity.hpp"

namespace draftlab::scenario {

enum class PlatenMode { none, bulk_density, stress };

struct Preparation {
  PlatenMode mode = PlatenMode::none;  // none: rained in, only seated under seating_kPa
  double target = 0;                   // kg/m3 (bulk_density) or kPa (stress)
  double platen_speed_m_per_s = 0.05;  // while loading and unloading, far from the target
  double seating_kPa = 1;              // the platen's touch that measures a rained-in sample's height
  // A density that needs more stress, or overlaps beyond this fraction of a radius, is refused as
  // out of reach (the elastic contacts spring back: what the platen gains under load is lost).
  double max_stress_kPa = 5000;
  double max_overlap_ratio = 0.3;
  double density_tolerance = 0.01;     // relative; cycles stop once the unloaded bed is within it
  int max_cycles = 6;
  double hold_s = 0.03;                // at the peak, platen held still
  double rest_s = 0.05;                // after the platen has lifted off
};

// "none", "density:KG_PER_M3" or "stress:KPA"; InputError names `field` otherwise.
Preparation parse_preparation(const std::string& text, const std::string& field = "--preparation");
std::string to_string(const Preparation& p);

// The walls a sample is made in (inner box [0, L] x [0, W] from z = 0), built by `walls` in the
// system with the given wall material; the default is five frictionless planes (open top).
struct Container {
  double length_m = 0.2;
  double width_m = 0.2;
  double sample_height_m = 0.15;  // the planned height of the prepared sample
  std::function<void(dem::System&, int wall_material)> walls;
};

struct PreparedSample {
  dem::System system;
  int soil = -1, steel = -1, wall = -1;  // materials
  int platen = -1;                        // the platen (a plane facing down), resting above the sample
  Container container;
  double surface_z_m = 0;                 // where the platen lost contact in its last unloading
  // The bulk density in the sample's core, a particle diameter in from the walls, the floor and
  // the surface (the walls order the packing next to them and leave it looser: a lab's mould
  // holds a hundred grains across, these samples ten). The density target is met here.
  double bulk_density_kg_per_m3 = 0;
  double solid_fraction = 0;               // bulk / particle density
  double core_bulk_density_kg_per_m3 = 0;  // the same figure
  double mould_bulk_density_kg_per_m3 = 0; // the whole sample: mass / (L W surface_z), walls and all
  double preconsolidation_kPa = 0;        // the largest platen stress held (rained only: the seating)
  int cycles = 0;
  bool target_met = true;                 // density mode: within the tolerance after unloading
  long particles = 0;
  long sphere_steps = 0;
  double wall_s = 0;
};

// The lab walls' interaction: frictionless and non-cohesive, so that a sample's strength is the
// soil's own contacts (the repose test's tube is the same).
dem::Interaction smooth_lab_wall(const ContactParameters& p, const Fidelity& f, double particle_radius_m);

// A target these particles cannot be brought to (too stiff to compress, or too slow): a property
// of the contact parameters, which a calibration records as a run that missed.
struct PreparationOutOfReach : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Rains the preset's particles into the container, settles, compresses and unloads. Throws
// PreparationOutOfReach when the target cannot be reached (stress above max_stress_kPa).
PreparedSample prepare_sample(const Fidelity& f, const ContactParameters& p, const Preparation& prep,
                              const Container& c, std::uint64_t seed = 1, int threads = 0);

// The platen's stress on the sample (kPa), from the force of the last step.
double platen_stress_kPa(const dem::System& s, int platen, double area_m2);

// A plane's height (its point's z).
double plane_z_m(const dem::System& s, int plane);

}  // namespace draftlab::scenario

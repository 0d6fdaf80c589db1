#pragma once
// Virtual soil-lab tests on the DEM soil, each on a sample of the same particles and preparation
// (platen_bed.hpp) as the tillage bin's bed, reporting what a soil lab reports:
//   density   bulk density, solid fraction and pre-consolidation stress of the prepared sample;
//   shear     a direct shear box at three or more normal stresses: peak and residual shear stress,
//             Mohr-Coulomb c and phi from the least-squares line of peak shear on normal stress;
//   triaxial  the equivalent built here: a cubical (true) triaxial cell of six rigid frictionless
//             walls, the four side walls servo-controlled to the confining pressure sigma3, the top
//             platen driven down at a constant speed; c and phi from the peak deviator at three
//             or more confining pressures (the s-t line, t = a + s sin phi);
//   cone      a cone penetrometer after ASAE S313 (30 deg cone; base 12.83 mm or scaled with the
//             particles, as the geometry says), cone index (force / base area) against depth;
//   repose    the angle of repose (repose.hpp).
// Sizes are in diameters of the preset's particle, so a coarser particle gets a larger box.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/platen_bed.hpp"

namespace draftlab::scenario {

struct LabGeometry {
  std::string name = "standard";
  // Density mould: a cube.
  double density_side_d = 8;
  // Shear box: square, two halves of equal height; sheared to this fraction of its length.
  double shear_length_d = 10;
  double shear_half_height_d = 3;
  double shear_travel_fraction = 0.3;
  double shear_speed_m_per_s = 0.05;
  // Triaxial: a cube, compressed to this axial strain at this platen speed.
  double triaxial_side_d = 8;
  double triaxial_strain = 0.25;
  double triaxial_speed_m_per_s = 0.05;
  // Cone: base diameter in particle diameters (0: the ASAE S313 12.83 mm cone as the thesis used),
  // container width in cone diameters (ASAE-type practice: >= 10), bed depth in particle diameters.
  double cone_diameter_d = 2;
  double cone_container_diameters = 10;
  double cone_bed_depth_d = 12;
  double cone_speed_m_per_s = 0.0305;  // ASAE S313: 1829 mm/min
  // Set (> 0), these replace the rules above.
  double cone_diameter_override_m = 0;
  double cone_container_override_m = 0;
};
// "standard" (the CLI's default) or "small" (tests, quick looks: fewer particles per box, a
// faster cone); InputError (field "--lab-size") otherwise.
LabGeometry lab_geometry(const std::string& name);

struct LabSetup {
  Fidelity fidelity;
  ContactParameters contact;
  Preparation preparation;
  LabGeometry geometry;
  std::uint64_t seed = 1;
  int threads = 0;
};

// The least-squares line y = a + b x with the standard errors of a and b (s^2 = SSR / (n - 2))
// and their covariance; n >= 3 (n = 2 fits exactly, with no standard error).
struct LineFit {
  double intercept = 0, slope = 0;
  double intercept_se = 0, slope_se = 0, covariance = 0;
  int n = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct MohrCoulomb {
  double cohesion_kPa = 0, cohesion_se_kPa = 0;
  double friction_angle_deg = 0, friction_angle_se_deg = 0;  // standard errors by the delta method
  int points = 0;
};
// tau = c + sigma tan(phi) (shear box).
MohrCoulomb mohr_coulomb_from_shear(const std::vector<double>& normal_kPa, const std::vector<double>& shear_kPa);
// Peak sigma1 at each sigma3: t = (s1 - s3)/2 = a + s sin(phi), s = (s1 + s3)/2, c = a / cos(phi).
MohrCoulomb mohr_coulomb_from_triaxial(const std::vector<double>& sigma3_kPa, const std::vector<double>& sigma1_kPa);

struct SampleInfo {
  double bulk_density_kg_per_m3 = 0;
  double mould_bulk_density_kg_per_m3 = 0;  // the whole sample, walls and all
  double solid_fraction = 0;
  double preconsolidation_kPa = 0;
  double height_m = 0;
  long particles = 0;
  int cycles = 0;
  bool target_met = true;
};
SampleInfo info_of(const PreparedSample& s);

struct DensityResult {
  SampleInfo sample;
  double container_side_m = 0;
  long sphere_steps = 0;
};
DensityResult run_density_test(const LabSetup& setup);

struct ShearCurve {
  double normal_stress_kPa = 0;      // on the shear plane at the peak (platen + soil above, corrected area)
  double peak_shear_kPa = 0;
  double residual_shear_kPa = 0;     // mean over the last quarter of the travel
  double peak_displacement_mm = 0;
  std::vector<double> displacement_mm, shear_kPa, normal_kPa;
  long sphere_steps = 0;             // this stress's consolidation and shear
};
struct ShearResult {
  std::vector<ShearCurve> curves;
  MohrCoulomb peak, residual;
  SampleInfo sample;
  double box_length_m = 0, box_height_m = 0;
  long sphere_steps = 0;
};
// One sample is prepared and each normal stress shears a copy of it.
ShearResult run_shear_test(const LabSetup& setup, const std::vector<double>& normal_stresses_kPa);

struct TriaxialPoint {
  double confining_kPa = 0;           // sigma3 held by the side walls (measured mean over the shear)
  double peak_axial_kPa = 0;          // sigma1 at the peak deviator
  double peak_deviator_kPa = 0;
  double axial_strain_at_peak = 0;
  long sphere_steps = 0;              // this cell's consolidation and compression
};
struct TriaxialResult {
  std::vector<TriaxialPoint> points;
  MohrCoulomb fit;
  SampleInfo sample;
  double side_m = 0;
  long sphere_steps = 0;
};
TriaxialResult run_triaxial_test(const LabSetup& setup, const std::vector<double>& confining_kPa);

struct ConeResult {
  double cone_diameter_m = 0;
  bool scaled_with_particles = true;  // false: the ASAE S313 12.83 mm cone
  double container_width_m = 0;
  double bed_depth_m = 0;
  std::vector<double> depth_mm, cone_index_kPa;  // base depth below the surface, per interval
  double cone_index_mean_kPa = 0;     // over the profile with the base below the surface
  double cone_index_se_kPa = 0;       // sd of the profile / sqrt(intervals): correlated, a lower bound
  SampleInfo sample;
  long sphere_steps = 0;
};
// InputError (field "--cone-diameter-mm") when the cone is as wide as the container or wider.
ConeResult run_cone_test(const LabSetup& setup);
// The shear and triaxial tests in their pieces, so that the stresses (independent simulations,
// each on a copy of one prepared sample) can run apart, on the ranks of mpirun (app/ranks.hpp):
// the sample prepared once and kept as a checkpoint, each stress run from it, and the fit of all
// of them in order. run_shear_test and run_triaxial_test are these pieces in one process.
enum class StrengthTest { shear, triaxial };
const char* to_string(StrengthTest t);
// InputError (--normal-stresses, --confining) unless three or more positive stresses.
void check_strength_stresses(StrengthTest test, const std::vector<double>& stresses_kPa);

struct LabSample {
  std::filesystem::path checkpoint;  // the prepared system: every stress starts from it
  SampleInfo info;
  int platen = -1;
  int walls = -1;         // shear: the ring; triaxial: the first side wall (x-, x+, y-, y+ follow)
  long sphere_steps = 0;  // of the preparation
};
// Prepares the test's sample and writes it to `checkpoint`.
LabSample prepare_strength_sample(const LabSetup& setup, StrengthTest test, const std::filesystem::path& checkpoint);
// Every input that shapes the sample (the whole lab geometry, so also what only the stresses
// use), as cache key parts: a stress's result is keyed by these and its stress.
std::map<std::string, std::string> strength_sample_key_parts(const LabSetup& setup, StrengthTest test);
// The sample kept in a cache folder (lab_HASH.dlckpt and its entry): made once, under a lock
// there, so another process on the folder (an MPI rank) waits for it and reads it.
LabSample strength_sample_from_cache(const LabSetup& setup, StrengthTest test, const std::filesystem::path& dir);
ShearCurve shear_at(const LabSetup& setup, const LabSample& sample, double normal_stress_kPa);
TriaxialPoint triaxial_at(const LabSetup& setup, const LabSample& sample, double confining_kPa);
// The fits of the curves (points), in the order of the stresses given.
ShearResult shear_result(const LabSetup& setup, const LabSample& sample, std::vector<ShearCurve> curves);
TriaxialResult triaxial_result(const LabSetup& setup, const LabSample& sample, std::vector<TriaxialPoint> points);

// The cone's base diameter and container width for a set-up (checked as run_cone_test does).
double cone_diameter_m(const LabSetup& setup);
double cone_container_width_m(const LabSetup& setup);

}  // namespace draftlab::scenario

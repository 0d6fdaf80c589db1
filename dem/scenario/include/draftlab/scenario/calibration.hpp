#pragma once
// Angle-of-repose calibration (thesis 5.4.4, Appendix C): the four contact parameters the thesis
// varied, the search for a set that gives a target angle, the Appendix C grid, and the
// calibration file that `draftlab predict --model dem` reads.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace draftlab::scenario {

struct ContactParameters {
  double surface_energy_J_per_m2 = 5.0;  // JKR (thesis Table 5.10 values as defaults)
  double restitution = 0.2;
  double static_friction = 0.4;
  double rolling_friction = 0.06;
  // The soil pairs' normal law: "hertz" (Hertz-Mindlin; JKR when the surface energy is > 0) or
  // "eepa" (dem::NormalLaw::eepa, n = chi = 3/2, loading stiffness from the modulus; the surface
  // energy must then be 0, EEPA carries its own adhesion). EEPA's values apply at the preset's
  // particle size as given (not scaled). Format-2 calibration files only.
  std::string normal_law = "hertz";
  double eepa_plasticity_ratio = 0.5;      // lambda_p in [0, 1)
  double eepa_adhesive_stiffness = 0;      // k_adh, N/m^1.5
  double eepa_constant_pull_off_N = 0;     // f0
};

// The Appendix C ranges: surface energy 5-20 J/m2, restitution 0.1-0.4, static friction
// 0.2-0.6, rolling friction 0.06-0.12. The search stays inside them.
struct ParameterBox {
  ContactParameters lo{5.0, 0.1, 0.2, 0.06};
  ContactParameters hi{20.0, 0.4, 0.6, 0.12};
};
std::vector<double> to_unit(const ContactParameters& p, const ParameterBox& box = {});
// "gamma=5;e=0.2;mu_s=0.4;mu_r=0.06", every digit kept (cache keys: a changed set is a new entry).
std::string contact_text(const ContactParameters& p);
ContactParameters from_unit(const std::vector<double>& u, const ParameterBox& box = {});

// One simulated angle of repose for a parameter set (a DEM run, or a model of one in tests).
using AngleOfRepose = std::function<double(const ContactParameters&)>;

struct CalibrationSearch {
  ContactParameters start;      // also the prior the search stays close to
  double target_deg = 34.0;     // thesis Table 5.1
  double tolerance_deg = 0.5;   // accepted as soon as |angle - target| <= this
  int max_simulations = 30;
  // Weight of the distance from the start in the objective (unit-box units, per deg^2): one
  // target angle cannot fix four parameters, so among the sets that meet it the search prefers
  // the one nearest the start (a maximum a posteriori estimate with a Gaussian prior).
  double prior_weight = 1.0;
};

struct CalibrationRun {
  ContactParameters parameters;
  double angle_deg;
};

struct CalibrationOutcome {
  ContactParameters best;
  double angle_deg = 0;
  bool converged = false;  // a run within tolerance was found
  std::vector<CalibrationRun> runs;
};

CalibrationOutcome calibrate_repose(const AngleOfRepose& angle, const CalibrationSearch& search);

// Appendix C: each simulation's parameters and the thesis's angle (empty where it printed "sticky").
struct GridRow {
  int sim_no = 0;
  ContactParameters parameters;
  std::optional<double> thesis_angle_deg;
};
std::vector<GridRow> read_appendix_c(const std::string& csv_path);

// The Appendix C grid (`calibrate repose --grid`): every row simulated in order, the first run
// nearest the target kept. each (when set) sees every run as it ends.
struct GridRun {
  GridRow row;
  double angle_deg = 0;
};
struct GridOutcome {
  std::vector<GridRun> runs;
  ContactParameters best;
  double angle_deg = 0;  // of best
};
GridOutcome calibrate_grid(const AngleOfRepose& angle, const std::vector<GridRow>& rows, double target_deg,
                           const std::function<void(const GridRun&)>& each = {});
// The grid's CSV, every run beside the thesis's angle ("sticky" where it printed none).
std::string grid_csv_header();
std::string grid_csv_line(const GridRun& run);  // ends in a newline

// The calibration file: "# comment" and "name = value" lines. Unknown names are refused (a typo
// must not silently fall back to a default).
struct Calibration {
  ContactParameters contact;
  double target_angle_deg = 0;
  double measured_angle_deg = 0;
  std::string fidelity;
  std::string method;      // "nelder-mead" or "grid"
  int simulations = 0;
  std::string engine_version;
  // Written as a comment line (e.g. that the search did not meet the target); not read back.
  std::string note;
  // Format 2 (draftlab calibrate soil): the particles' density and the bed's preparation, and the
  // lab set-up the calibration's figures were measured on (so `soiltest` gives them again). In
  // format 2 the angle-of-repose fields are optional (0 when the repose was not a target).
  int format_version = 1;
  double particle_density_kg_per_m3 = 1818;
  std::string bed_preparation = "none";  // parse_preparation's text (platen_bed.hpp)
  std::string lab_size = "standard";     // soil_lab.hpp
  std::string strength_test = "triaxial";
  std::vector<double> normal_stresses_kPa = {10, 20, 40};
  std::vector<double> confining_kPa = {10, 20, 40};
  long lab_seed = 1;
  std::vector<std::string> comments;     // written as comment lines (the target table); not read back
};
inline constexpr const char* kCalibrationFormat = "draftlab-dem-calibration/1";
inline constexpr const char* kSoilCalibrationFormat = "draftlab-dem-calibration/2";
void write_calibration(const std::filesystem::path& file, const Calibration& c);
// Throws InputError naming the file, line and field.
Calibration read_calibration(const std::filesystem::path& file);

}  // namespace draftlab::scenario

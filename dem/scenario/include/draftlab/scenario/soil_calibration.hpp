#pragma once
// Calibration of the DEM soil on the lab tests a user measured (draftlab calibrate soil): the
// targets file, the lab figures a contact set gives (soil_lab.hpp), the search (a space-filling
// screen, then Nelder-Mead from its best point, optimiser.hpp) for the set nearest every target
// at once, weighted by the targets' uncertainties, and the table of every target against what the
// calibrated soil gives. The draft is never a target.
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/soil_lab.hpp"

namespace draftlab::scenario {

// The figures a target may name, with their units in the name.
const std::vector<std::string>& soil_figure_names();

struct SoilTarget {
  std::string name;
  double value = 0;
  double uncertainty = 0;  // one standard uncertainty, same unit
  std::string source;
  long line = 0;
};

// CSV with columns target,value,uncertainty[,source] ('#' comments). An unknown name, a repeated
// one, a value out of its physical range (a negative density, an angle outside [0, 90)) or an
// uncertainty <= 0 is an InputError naming the file, line and field. No target at all too.
std::vector<SoilTarget> read_soil_targets(const std::string& path);

struct Figure {
  double value = 0;
  double standard_error = 0;
  bool has_standard_error = false;
};
using SoilFigures = std::map<std::string, Figure>;

// What the lab runs for a figure besides the set-up: the strength test ("triaxial", as the thesis
// measured c and phi, or "shear") and its stresses.
struct SoilLabPlan {
  std::string strength_test = "triaxial";
  std::vector<double> normal_stresses_kPa = {10, 20, 40};
  std::vector<double> confining_kPa = {10, 20, 40};
};

// Runs the tests the wanted figures need (density, the strength test, cone, repose) on one set-up.
SoilFigures run_soil_lab(const LabSetup& setup, const SoilLabPlan& plan, const std::set<std::string>& wanted);

// The contact parameters searched (restitution stays at the start's: the tests are quasi-static).
// The first is the law's adhesion: the surface energy (hertz: JKR) or, when the start's normal law
// is eepa, its adhesive stiffness, the pull-off that grows with the plastic overlap (its plasticity
// ratio and constant pull-off stay at the start's).
struct SoilParameterBox {
  double gamma_lo = 0, gamma_hi = 20;  // J/m2 at the thesis's 4 mm (Fidelity::scale_surface_energy)
  // N/m^1.5 at `fast`'s particles: from 1.25e5 up (plasticity ratio 0.7) every rained bed had its
  // spheres 30 % of a radius into each other before the platen bore (2026-12-25 calibration study).
  double eepa_adhesive_stiffness_lo = 0, eepa_adhesive_stiffness_hi = 1e5;
  double mu_s_lo = 0.05, mu_s_hi = 1.0;
  double mu_r_lo = 0, mu_r_hi = 0.2;
};

struct SoilCalibrationSearch {
  ContactParameters start;  // the first run, and the restitution of every run
  SoilParameterBox box;
  int screen = 8;           // space-filling points (Halton) before the optimiser, the start included
  int max_simulations = 30; // each one the whole set of tests the targets need
};

struct TargetRow {
  SoilTarget target;
  Figure achieved;
  double z = 0;     // (achieved - target) / uncertainty
  bool met = false; // |z| <= 1
};

struct SoilRun {
  ContactParameters contact;
  SoilFigures figures;
  double objective = 0;  // sum of z^2 over the targets; infinite when unmade
  std::string unmade;    // why the lab could not test it (LabRunNotMade and its causes), else empty
};

struct SoilCalibrationOutcome {
  ContactParameters best;
  SoilFigures figures;
  std::vector<TargetRow> table;
  std::vector<SoilRun> runs;
  int best_run = 0;       // 1-based
  std::string statement;  // which targets were met together and which could not be
};

// The screen's parameter sets in the order calibrate_soil runs them (the start, then the Halton
// points the budget allows, each once): independent runs, which mpirun's ranks can share.
std::vector<ContactParameters> soil_screen(const SoilCalibrationSearch& search);

using SoilLabRunner = std::function<SoilFigures(const ContactParameters&)>;
// A set the lab cannot test (its bed cannot be made, PreparationOutOfReach, or its simulation is
// unstable, dem::InstabilityError): calibrate_soil records it as a run that misses every target.
struct LabRunNotMade : std::runtime_error {
  using std::runtime_error::runtime_error;
};
SoilCalibrationOutcome calibrate_soil(const SoilLabRunner& lab, const std::vector<SoilTarget>& targets,
                                      const SoilCalibrationSearch& search);

// The table rows for a set of figures.
std::vector<TargetRow> target_table(const std::vector<SoilTarget>& targets, const SoilFigures& figures);

}  // namespace draftlab::scenario

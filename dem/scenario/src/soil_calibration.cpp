#include "draftlab/scenario/soil_calibration.hpp"

#include "draftlab/scenario/platen_bed.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/dem/system.hpp"
#include "draftlab/scenario/optimiser.hpp"
#include "draftlab/scenario/platen_bed.hpp"
#include "draftlab/scenario/repose.hpp"

namespace draftlab::scenario {
namespace {

struct Range {
  double lo, hi;
  bool lo_open;
};

// The physical range of each figure (a target outside it is a typo, not a soil).
Range range_of(const std::string& name) {
  if (name == "bulk_density_kg_per_m3") return {0, 20000, true};
  if (name == "cone_index_kPa") return {0, 1e6, true};
  if (name == "cohesion_kPa") return {0, 1e5, false};
  if (name == "friction_angle_deg") return {0, 90, false};
  return {0, 90, true};  // repose_angle_deg
}

// Halton point k (k >= 1) in bases 2, 3, 5: a space-filling screen of the unit cube.
std::vector<double> halton(int k) {
  std::vector<double> u;
  for (int base : {2, 3, 5}) {
    double f = 1, r = 0;
    for (int i = k; i > 0; i /= base) {
      f /= base;
      r += f * (i % base);
    }
    u.push_back(r);
  }
  return u;
}

bool is_eepa(const ContactParameters& p) { return p.normal_law == "eepa"; }

ContactParameters from_box(const std::vector<double>& u, const SoilParameterBox& b, const ContactParameters& start) {
  ContactParameters p = start;
  if (is_eepa(start))
    p.eepa_adhesive_stiffness =
        b.eepa_adhesive_stiffness_lo + u[0] * (b.eepa_adhesive_stiffness_hi - b.eepa_adhesive_stiffness_lo);
  else
    p.surface_energy_J_per_m2 = b.gamma_lo + u[0] * (b.gamma_hi - b.gamma_lo);
  p.static_friction = b.mu_s_lo + u[1] * (b.mu_s_hi - b.mu_s_lo);
  p.rolling_friction = b.mu_r_lo + u[2] * (b.mu_r_hi - b.mu_r_lo);
  return p;
}

std::vector<double> to_box(const ContactParameters& p, const SoilParameterBox& b) {
  auto unit = [](double v, double lo, double hi) { return std::clamp((v - lo) / (hi - lo), 0.0, 1.0); };
  const double adhesion = is_eepa(p) ? unit(p.eepa_adhesive_stiffness, b.eepa_adhesive_stiffness_lo, b.eepa_adhesive_stiffness_hi)
                                     : unit(p.surface_energy_J_per_m2, b.gamma_lo, b.gamma_hi);
  return {adhesion, unit(p.static_friction, b.mu_s_lo, b.mu_s_hi), unit(p.rolling_friction, b.mu_r_lo, b.mu_r_hi)};
}

std::string describe_contact(const ContactParameters& p) {
  char buf[200];
  if (is_eepa(p))
    std::snprintf(buf, sizeof buf,
                  "EEPA adhesive stiffness %g N/m^1.5 (plasticity ratio %g, constant pull-off %g N), static friction "
                  "%g, rolling friction %g",
                  p.eepa_adhesive_stiffness, p.eepa_plasticity_ratio, p.eepa_constant_pull_off_N, p.static_friction,
                  p.rolling_friction);
  else
    std::snprintf(buf, sizeof buf, "surface energy %g J/m2, static friction %g, rolling friction %g",
                  p.surface_energy_J_per_m2, p.static_friction, p.rolling_friction);
  return buf;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += i + 1 == v.size() ? " and " : ", ";
    s += v[i];
  }
  return s;
}

}  // namespace

const std::vector<std::string>& soil_figure_names() {
  static const std::vector<std::string> names = {"bulk_density_kg_per_m3", "cone_index_kPa", "cohesion_kPa",
                                                 "friction_angle_deg", "repose_angle_deg"};
  return names;
}

std::vector<SoilTarget> read_soil_targets(const std::string& path) {
  const csv::Table t = csv::read_file(path);
  const auto c_name = t.require_column("target"), c_value = t.require_column("value"),
             c_unc = t.require_column("uncertainty");
  const auto c_source = t.column("source");
  std::vector<SoilTarget> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    SoilTarget s;
    s.line = t.row_lines[i];
    s.name = t.cell(i, c_name);
    const auto& known = soil_figure_names();
    if (std::find(known.begin(), known.end(), s.name) == known.end())
      throw InputError(t.where(i, c_name), "unknown target '" + s.name + "' (known: bulk_density_kg_per_m3, "
                                           "cone_index_kPa, cohesion_kPa, friction_angle_deg, repose_angle_deg)");
    for (const SoilTarget& o : out)
      if (o.name == s.name)
        throw InputError(t.where(i, c_name), "target '" + s.name + "' given twice (first on line " +
                                                 std::to_string(o.line) + ")");
    s.value = t.number(i, c_value);
    const Range r = range_of(s.name);
    if (s.value < r.lo || (r.lo_open && s.value == r.lo) || s.value >= r.hi)
      throw InputError(t.where(i, c_value), key_number(s.value) + " is outside the range of " + s.name + " (" +
                                                (r.lo_open ? "(" : "[") + key_number(r.lo) + ", " +
                                                key_number(r.hi) + "))");
    s.uncertainty = t.number(i, c_unc);
    if (!(s.uncertainty > 0))
      throw InputError(t.where(i, c_unc), "the uncertainty must be positive (one standard uncertainty of " + s.name +
                                              ")");
    if (c_source) s.source = t.cell(i, *c_source);
    out.push_back(s);
  }
  if (out.empty()) throw InputError({.file = path, .field = "target"}, "no target in the file");
  return out;
}

SoilFigures run_soil_lab(const LabSetup& setup, const SoilLabPlan& plan, const std::set<std::string>& wanted) {
  SoilFigures f;
  if (wanted.count("bulk_density_kg_per_m3")) {
    const DensityResult d = run_density_test(setup);
    f["bulk_density_kg_per_m3"] = {d.sample.bulk_density_kg_per_m3, 0, false};
  }
  if (wanted.count("cohesion_kPa") || wanted.count("friction_angle_deg")) {
    MohrCoulomb m;
    if (plan.strength_test == "shear") m = run_shear_test(setup, plan.normal_stresses_kPa).peak;
    else if (plan.strength_test == "triaxial") m = run_triaxial_test(setup, plan.confining_kPa).fit;
    else throw InputError({.field = "--strength-test"}, "unknown strength test '" + plan.strength_test +
                                                            "' (known: triaxial, shear)");
    f["cohesion_kPa"] = {m.cohesion_kPa, m.cohesion_se_kPa, m.points > 2};
    f["friction_angle_deg"] = {m.friction_angle_deg, m.friction_angle_se_deg, m.points > 2};
  }
  if (wanted.count("cone_index_kPa")) {
    const ConeResult c = run_cone_test(setup);
    f["cone_index_kPa"] = {c.cone_index_mean_kPa, c.cone_index_se_kPa, c.cone_index_kPa.size() > 1};
  }
  if (wanted.count("repose_angle_deg")) {
    ReposeOptions o;
    o.seed = setup.seed;
    o.threads = setup.threads;
    const ReposeResult r = run_repose(setup.fidelity, setup.contact, o);
    f["repose_angle_deg"] = {r.mean_deg, r.standard_error_deg, r.heaps.size() > 1 && !r.standing};
  }
  return f;
}

std::vector<TargetRow> target_table(const std::vector<SoilTarget>& targets, const SoilFigures& figures) {
  std::vector<TargetRow> rows;
  for (const SoilTarget& t : targets) {
    TargetRow r{t, {}, std::numeric_limits<double>::infinity(), false};
    if (const auto it = figures.find(t.name); it != figures.end()) {
      r.achieved = it->second;
      r.z = (r.achieved.value - t.value) / t.uncertainty;
      r.met = std::abs(r.z) <= 1;
    }
    rows.push_back(r);
  }
  return rows;
}

namespace {

// The screen's points in the unit box: the start's, then Halton's, as many as the budget allows.
std::vector<std::vector<double>> screen_points(const SoilCalibrationSearch& search) {
  const int screen = std::min(std::max(1, search.screen), search.max_simulations);
  std::vector<std::vector<double>> u{to_box(search.start, search.box)};
  for (int k = 1; k < screen; ++k) u.push_back(halton(k));
  return u;
}

ContactParameters parameters_at(const std::vector<double>& u, const SoilCalibrationSearch& search) {
  return u == to_box(search.start, search.box) ? search.start : from_box(u, search.box, search.start);
}

}  // namespace

std::vector<ContactParameters> soil_screen(const SoilCalibrationSearch& search) {
  std::vector<ContactParameters> out;
  std::set<std::vector<double>> seen;
  for (const auto& u : screen_points(search))
    if (seen.insert(u).second) out.push_back(parameters_at(u, search));
  return out;
}

SoilCalibrationOutcome calibrate_soil(const SoilLabRunner& lab, const std::vector<SoilTarget>& targets,
                                      const SoilCalibrationSearch& search) {
  if (search.max_simulations < 1) throw InputError({.field = "--max-runs"}, "must be at least 1");
  SoilCalibrationOutcome out;
  const SoilParameterBox& box = search.box;
  const std::vector<double> u0 = to_box(search.start, box);
  std::map<std::vector<double>, double> seen;  // a point the optimiser revisits is not simulated again
  auto objective = [&](const std::vector<double>& u) {
    if (const auto it = seen.find(u); it != seen.end()) return it->second;
    if (static_cast<int>(out.runs.size()) >= search.max_simulations) return 1e300;
    const ContactParameters p = parameters_at(u, search);
    SoilRun run{p, {}, 0, {}};
    try {
      run.figures = lab(p);
    } catch (const PreparationOutOfReach& e) {
      run.unmade = e.what();  // a set whose bed cannot be made misses every target
    } catch (const dem::InstabilityError& e) {
      run.unmade = e.what();
    } catch (const LabRunNotMade& e) {
      run.unmade = e.what();
    }
    for (const TargetRow& r : target_table(targets, run.figures)) run.objective += r.z * r.z;
    out.runs.push_back(run);
    seen[u] = run.objective;
    return run.objective;
  };
  // Screen: the start, then Halton points, as many as the budget allows (soil_screen).
  const auto screen = screen_points(search);
  std::vector<double> best_u = u0;
  double best_f = objective(u0);
  for (std::size_t k = 1; k < screen.size(); ++k) {
    const double v = objective(screen[k]);
    if (v < best_f) best_f = v, best_u = screen[k];
  }
  // Then the optimiser from the best screened point, with what is left of the budget.
  const int left = search.max_simulations - static_cast<int>(out.runs.size());
  if (left > 0) {
    NelderMeadOptions o;
    o.initial_step = 0.15;
    o.max_evaluations = left + 1;  // its first point is the screened best, already run
    o.accept = [&](const std::vector<double>&, double) {
      return static_cast<int>(out.runs.size()) >= search.max_simulations;
    };
    nelder_mead(objective, best_u, o);
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < out.runs.size(); ++i)
    if (out.runs[i].objective < out.runs[best].objective) best = i;
  out.best_run = static_cast<int>(best) + 1;
  out.best = out.runs[best].contact;
  out.figures = out.runs[best].figures;
  out.table = target_table(targets, out.figures);

  // Which targets were met together, and for each one missed whether any run met it (then what
  // that run missed instead: the targets it cannot be met together with in the searched box).
  std::vector<std::string> met, missed;
  for (const TargetRow& r : out.table) (r.met ? met : missed).push_back(r.target.name);
  std::ostringstream s;
  if (missed.empty()) {
    s << "All " << out.table.size() << " targets were met together (each within its uncertainty) by run "
      << out.best_run << " (" << describe_contact(out.best) << ").";
  } else {
    s << (met.empty() ? "No target was met" : "Met together: " + join(met)) << " (run " << out.best_run << ", "
      << describe_contact(out.best) << "). ";
    for (const std::string& name : missed) {
      int alone = -1;
      double alone_f = 1e300;
      for (std::size_t i = 0; i < out.runs.size(); ++i) {
        const auto rows = target_table(targets, out.runs[i].figures);
        for (const TargetRow& r : rows)
          if (r.target.name == name && r.met && out.runs[i].objective < alone_f) alone = static_cast<int>(i), alone_f = out.runs[i].objective;
      }
      if (alone < 0) {
        double z = 0;
        for (const TargetRow& r : out.table)
          if (r.target.name == name) z = r.z;
        s << name << " was met by no run of the " << out.runs.size()
          << " in the searched box (the calibrated set misses it by " << key_number(std::round(100 * z) / 100)
          << " uncertainties). ";
        continue;
      }
      std::vector<std::string> then_missed;
      for (const TargetRow& r : target_table(targets, out.runs[static_cast<std::size_t>(alone)].figures))
        if (!r.met) then_missed.push_back(r.target.name);
      s << name << " was met by run " << alone + 1 << " (" << describe_contact(out.runs[static_cast<std::size_t>(alone)].contact)
        << "), which missed " << join(then_missed) << ": " << name << " could not be met together with "
        << join(then_missed) << " in the searched box. ";
    }
  }
  out.statement = s.str();
  if (!out.statement.empty() && out.statement.back() == ' ') out.statement.pop_back();
  return out;
}

}  // namespace draftlab::scenario

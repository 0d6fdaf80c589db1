#include "draftlab/scenario/calibration.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/optimiser.hpp"
#include "draftlab/scenario/platen_bed.hpp"

namespace draftlab::scenario {
namespace {

std::vector<double> as_vector(const ContactParameters& p) {
  return {p.surface_energy_J_per_m2, p.restitution, p.static_friction, p.rolling_friction};
}

ContactParameters from_vector(const std::vector<double>& v) { return {v[0], v[1], v[2], v[3]}; }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::string contact_text(const ContactParameters& p) {
  std::string t = "gamma=" + key_number(p.surface_energy_J_per_m2) + ";e=" + key_number(p.restitution) +
                  ";mu_s=" + key_number(p.static_friction) + ";mu_r=" + key_number(p.rolling_friction);
  if (p.normal_law == "eepa")
    t += ";eepa=" + key_number(p.eepa_plasticity_ratio) + "," + key_number(p.eepa_adhesive_stiffness) + "," +
         key_number(p.eepa_constant_pull_off_N);
  return t;
}

std::vector<double> to_unit(const ContactParameters& p, const ParameterBox& box) {
  const auto v = as_vector(p), lo = as_vector(box.lo), hi = as_vector(box.hi);
  std::vector<double> u(4);
  for (std::size_t i = 0; i < 4; ++i) u[i] = (v[i] - lo[i]) / (hi[i] - lo[i]);
  return u;
}

ContactParameters from_unit(const std::vector<double>& u, const ParameterBox& box) {
  const auto lo = as_vector(box.lo), hi = as_vector(box.hi);
  std::vector<double> v(4);
  for (std::size_t i = 0; i < 4; ++i) v[i] = lo[i] + u[i] * (hi[i] - lo[i]);
  return from_vector(v);
}

CalibrationOutcome calibrate_repose(const AngleOfRepose& angle, const CalibrationSearch& search) {
  CalibrationOutcome out;
  const std::vector<double> u0 = to_unit(search.start);
  bool met = false;
  auto objective = [&](const std::vector<double>& u) {
    // The start itself, not its round trip through the unit box: a last-bit change is enough
    // for a DEM run to diverge.
    const ContactParameters p = u == u0 ? search.start : from_unit(u);
    const double a = angle(p);
    out.runs.push_back({p, a});
    double d2 = 0;
    for (std::size_t i = 0; i < u.size(); ++i) d2 += (u[i] - u0[i]) * (u[i] - u0[i]);
    met = std::abs(a - search.target_deg) <= search.tolerance_deg;
    return (a - search.target_deg) * (a - search.target_deg) + search.prior_weight * d2;
  };
  NelderMeadOptions o;
  o.max_evaluations = search.max_simulations;
  o.accept = [&](const std::vector<double>&, double) { return met; };
  const NelderMeadResult r = nelder_mead(objective, u0, o);
  // The answer is the run closest to the target (the objective also weighs the prior, but the
  // user asked for an angle).
  const CalibrationRun* best = &out.runs.front();
  for (const CalibrationRun& run : out.runs)
    if (std::abs(run.angle_deg - search.target_deg) < std::abs(best->angle_deg - search.target_deg)) best = &run;
  if (r.reached_target) best = &out.runs.back();
  out.best = best->parameters;
  out.angle_deg = best->angle_deg;
  out.converged = std::abs(out.angle_deg - search.target_deg) <= search.tolerance_deg;
  return out;
}

std::vector<GridRow> read_appendix_c(const std::string& csv_path) {
  const csv::Table t = csv::read_file(csv_path);
  const auto c_no = t.require_column("sim_no"), c_g = t.require_column("surface_energy_J_m2"),
             c_e = t.require_column("restitution"), c_s = t.require_column("static_friction"),
             c_r = t.require_column("rolling_friction"), c_a = t.require_column("angle_of_repose_deg");
  std::vector<GridRow> rows;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    GridRow g;
    g.sim_no = static_cast<int>(t.integer(i, c_no));
    g.parameters = {t.number(i, c_g), t.number(i, c_e), t.number(i, c_s), t.number(i, c_r)};
    if (t.cell(i, c_a) != "sticky") g.thesis_angle_deg = t.number(i, c_a);
    rows.push_back(g);
  }
  return rows;
}

GridOutcome calibrate_grid(const AngleOfRepose& angle, const std::vector<GridRow>& rows, double target_deg,
                           const std::function<void(const GridRun&)>& each) {
  GridOutcome out;
  double best_err = 1e300;
  for (const auto& row : rows) {
    out.runs.push_back({row, angle(row.parameters)});
    const GridRun& run = out.runs.back();
    if (each) each(run);
    if (std::abs(run.angle_deg - target_deg) < best_err) {
      best_err = std::abs(run.angle_deg - target_deg);
      out.best = row.parameters;
      out.angle_deg = run.angle_deg;
    }
  }
  return out;
}

std::string grid_csv_header() {
  return "sim_no,surface_energy_J_m2,restitution,static_friction,rolling_friction,thesis_angle_deg,draftlab_angle_deg\n";
}

std::string grid_csv_line(const GridRun& run) {
  const GridRow& row = run.row;
  char line[200];
  std::snprintf(line, sizeof line, "%d,%g,%g,%g,%g,%s,%.2f\n", row.sim_no, row.parameters.surface_energy_J_per_m2,
                row.parameters.restitution, row.parameters.static_friction, row.parameters.rolling_friction,
                row.thesis_angle_deg ? key_number(*row.thesis_angle_deg).c_str() : "sticky", run.angle_deg);
  return line;
}

namespace {

std::string number_list(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += key_number(x);
  }
  return s;
}

}  // namespace

void write_calibration(const std::filesystem::path& file, const Calibration& c) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ostringstream out;
  const bool soil = c.format_version == 2;
  out << (soil ? "# draftlab DEM calibration on soil-lab targets (draftlab calibrate soil)\n"
               : "# draftlab DEM calibration by the angle of repose (draftlab calibrate repose)\n");
  if (!c.note.empty()) out << "# " << c.note << "\n";
  for (const std::string& line : c.comments) out << "# " << line << "\n";
  out
      << "format = " << (soil ? kSoilCalibrationFormat : kCalibrationFormat) << "\n"
      << "surface_energy_J_per_m2 = " << key_number(c.contact.surface_energy_J_per_m2) << "\n"
      << "restitution = " << key_number(c.contact.restitution) << "\n"
      << "static_friction = " << key_number(c.contact.static_friction) << "\n"
      << "rolling_friction = " << key_number(c.contact.rolling_friction) << "\n"
      << "target_angle_deg = " << key_number(c.target_angle_deg) << "\n"
      << "measured_angle_deg = " << key_number(c.measured_angle_deg) << "\n"
      << "fidelity = " << c.fidelity << "\n"
      << "method = " << c.method << "\n"
      << "simulations = " << c.simulations << "\n"
      << "engine_version = " << c.engine_version << "\n";
  if (soil)
    out << "particle_density_kg_per_m3 = " << key_number(c.particle_density_kg_per_m3) << "\n"
        << "bed_preparation = " << c.bed_preparation << "\n"
        << "lab_size = " << c.lab_size << "\n"
        << "strength_test = " << c.strength_test << "\n"
        << "normal_stresses_kPa = " << number_list(c.normal_stresses_kPa) << "\n"
        << "confining_kPa = " << number_list(c.confining_kPa) << "\n"
        << "lab_seed = " << c.lab_seed << "\n";
  if (soil && c.contact.normal_law == "eepa")
    out << "normal_law = eepa\n"
        << "eepa_plasticity_ratio = " << key_number(c.contact.eepa_plasticity_ratio) << "\n"
        << "eepa_adhesive_stiffness = " << key_number(c.contact.eepa_adhesive_stiffness) << "\n"
        << "eepa_constant_pull_off_N = " << key_number(c.contact.eepa_constant_pull_off_N) << "\n";
  write_file_replacing(file, out.str());
}

Calibration read_calibration(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw InputError({.file = name, .field = "--calibration"}, "cannot open the calibration file");
  std::map<std::string, std::pair<std::string, long>> kv;
  std::string line;
  for (long no = 1; std::getline(in, line); ++no) {
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto eq = s.find('=');
    if (eq == std::string::npos)
      throw InputError({.file = name, .line = no}, "expected 'name = value', got '" + s + "'");
    const std::string key = trim(s.substr(0, eq));
    if (kv.count(key)) throw InputError({.file = name, .line = no, .field = key}, "given twice");
    kv[key] = {trim(s.substr(eq + 1)), no};
  }
  static const std::set<std::string> known = {"format",          "surface_energy_J_per_m2", "restitution",
                                              "static_friction", "rolling_friction",        "target_angle_deg",
                                              "measured_angle_deg", "fidelity",             "method",
                                              "simulations",     "engine_version"};
  static const std::set<std::string> soil_keys = {"particle_density_kg_per_m3", "bed_preparation", "lab_size",
                                                  "strength_test", "normal_stresses_kPa", "confining_kPa",
                                                  "lab_seed", "normal_law", "eepa_plasticity_ratio",
                                                  "eepa_adhesive_stiffness", "eepa_constant_pull_off_N"};
  const auto fmt = kv.find("format");
  const bool soil = fmt != kv.end() && fmt->second.first == kSoilCalibrationFormat;
  for (const auto& [key, v] : kv)
    if (!known.count(key) && !(soil && soil_keys.count(key)))
      throw InputError({.file = name, .line = v.second, .field = key}, "unknown setting");
  auto text = [&](const std::string& key) -> std::pair<std::string, long> {
    const auto it = kv.find(key);
    if (it == kv.end()) throw InputError({.file = name, .field = key}, "missing from the calibration file");
    return it->second;
  };
  auto number = [&](const std::string& key, double lo, double hi) {
    const auto [v, no] = text(key);
    try {
      std::size_t used = 0;
      const double x = std::stod(v, &used);
      if (used == v.size() && std::isfinite(x) && x >= lo && x <= hi) return x;
    } catch (const std::exception&) {
    }
    throw InputError({.file = name, .line = no, .field = key},
                     "'" + v + "' is not a number in [" + key_number(lo) + ", " + key_number(hi) + "]");
  };
  if (const auto [f, no] = text("format"); f != kCalibrationFormat && f != kSoilCalibrationFormat)
    throw InputError({.file = name, .line = no, .field = "format"}, "unsupported format '" + f + "' (expected " +
                                                                        kCalibrationFormat + " or " +
                                                                        kSoilCalibrationFormat + ")");
  Calibration c;
  c.format_version = soil ? 2 : 1;
  c.contact.surface_energy_J_per_m2 = number("surface_energy_J_per_m2", 0, 1e6);
  c.contact.restitution = number("restitution", 1e-6, 1);
  c.contact.static_friction = number("static_friction", 0, 10);
  c.contact.rolling_friction = number("rolling_friction", 0, 10);
  if (!soil || kv.count("target_angle_deg")) c.target_angle_deg = number("target_angle_deg", 0, 90);
  if (!soil || kv.count("measured_angle_deg")) c.measured_angle_deg = number("measured_angle_deg", 0, 90);
  c.fidelity = text("fidelity").first;
  c.method = text("method").first;
  c.simulations = static_cast<int>(number("simulations", 0, 1e9));
  c.engine_version = text("engine_version").first;
  if (soil) {
    c.particle_density_kg_per_m3 = number("particle_density_kg_per_m3", 1, 20000);
    const auto [prep, prep_no] = text("bed_preparation");
    try {
      parse_preparation(prep, "bed_preparation");
    } catch (const InputError& e) {
      throw InputError({.file = name, .line = prep_no, .field = "bed_preparation"}, e.what());
    }
    c.bed_preparation = prep;
    const auto [size, size_no] = text("lab_size");
    if (size != "standard" && size != "small")
      throw InputError({.file = name, .line = size_no, .field = "lab_size"}, "'" + size + "' is not standard or small");
    c.lab_size = size;
    const auto [test, test_no] = text("strength_test");
    if (test != "triaxial" && test != "shear")
      throw InputError({.file = name, .line = test_no, .field = "strength_test"},
                       "'" + test + "' is not triaxial or shear");
    c.strength_test = test;
    auto list = [&](const std::string& key) {
      const auto [v, no] = text(key);
      std::vector<double> out;
      std::stringstream ss(v);
      std::string item;
      while (std::getline(ss, item, ',')) {
        try {
          std::size_t used = 0;
          const double x = std::stod(trim(item), &used);
          if (used == trim(item).size() && std::isfinite(x) && x > 0) {
            out.push_back(x);
            continue;
          }
        } catch (const std::exception&) {
        }
        throw InputError({.file = name, .line = no, .field = key}, "'" + v + "' is not a list of positive numbers");
      }
      if (out.size() < 3)
        throw InputError({.file = name, .line = no, .field = key}, "needs three or more stresses");
      return out;
    };
    c.normal_stresses_kPa = list("normal_stresses_kPa");
    c.confining_kPa = list("confining_kPa");
    c.lab_seed = static_cast<long>(number("lab_seed", 0, 1e15));
    if (kv.count("normal_law")) {
      const auto [law, law_no] = text("normal_law");
      if (law != "hertz" && law != "eepa")
        throw InputError({.file = name, .line = law_no, .field = "normal_law"}, "'" + law + "' is not hertz or eepa");
      c.contact.normal_law = law;
    }
    const bool eepa = c.contact.normal_law == "eepa";
    for (const char* key : {"eepa_plasticity_ratio", "eepa_adhesive_stiffness", "eepa_constant_pull_off_N"})
      if (!eepa && kv.count(key))
        throw InputError({.file = name, .line = kv[key].second, .field = key}, "set only with normal_law = eepa");
    if (eepa) {
      if (kv.count("eepa_plasticity_ratio")) c.contact.eepa_plasticity_ratio = number("eepa_plasticity_ratio", 0, 0.999999);
      if (kv.count("eepa_adhesive_stiffness")) c.contact.eepa_adhesive_stiffness = number("eepa_adhesive_stiffness", 0, 1e15);
      if (kv.count("eepa_constant_pull_off_N")) c.contact.eepa_constant_pull_off_N = number("eepa_constant_pull_off_N", 0, 1e6);
      if (c.contact.surface_energy_J_per_m2 > 0)
        throw InputError({.file = name, .line = kv["surface_energy_J_per_m2"].second, .field = "surface_energy_J_per_m2"},
                         "must be 0 with normal_law = eepa (EEPA carries its own adhesion)");
    }
  }
  return c;
}

}  // namespace draftlab::scenario

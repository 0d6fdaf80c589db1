#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "command.hpp"
#include "ranks.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/dem/system.hpp"
#include "draftlab/dist/share.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/platen_bed.hpp"
#include "draftlab/scenario/soil_lab_report.hpp"

namespace draftlab::app {

std::vector<double> stress_list(const QCommandLineParser& p, const QString& option);
namespace {

scenario::ContactParameters parse_contact(const std::string& text) {
  double v[4];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4)
    throw InputError({.field = "--start"}, "expected GAMMA,E,MU_S,MU_R, got '" + text + "'");
  return {v[0], v[1], v[2], v[3]};
}

void add_figures(JsonWriter& j, const scenario::SoilFigures& f) {
  j.begin_object();
  for (const auto& [name, fig] : f) {
    j.field(name, fig.value);
    if (fig.has_standard_error) j.field(name + "_se", fig.standard_error);
  }
  j.end_object();
}

std::string numbers_text(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += scenario::key_number(x);
  }
  return s;
}

// The lab runs of one calibration (every test the targets need, for one parameter set), kept in
// the prediction cache (--cache) under every input that shapes them, so that a rerun resumes and
// mpirun's ranks share the screen: its sets are independent (the optimiser's follow each other).
class SoilLabRuns : public CachedJobs {
 public:
  SoilLabRuns(const scenario::Calibration& cal, std::set<std::string> wanted, int threads, int samples,
              std::optional<std::filesystem::path> dir, std::vector<scenario::ContactParameters> screen)
      : CachedJobs(std::move(dir)), cal_(cal), plan_(scenario::lab_plan_from(cal)), wanted_(std::move(wanted)),
        threads_(threads), samples_(samples), screen_(std::move(screen)) {}
  struct Run {
    scenario::SoilFigures figures;  // none when its bed could not be made
    double wall_s = 0;  // of the simulation, also when read back from the cache
    std::string unmade;  // why the lab could not test it: a run that misses every target
    bool unstable = false;  // unmade because its simulation was unstable (else its bed was not made)
  };
  // A parameter set's figures: each the mean over the samples (seeds lab_seed, lab_seed + 1, ...),
  // its standard error the samples' scatter over sqrt(n) when there are several.
  Run result(const scenario::ContactParameters& c) const {
    std::vector<Run> each;
    for (int k = 0; k < samples_; ++k) each.push_back(sample(c, k));
    if (samples_ == 1) return each.front();
    Run r;
    for (const Run& one : each) {
      r.wall_s += one.wall_s;
      if (r.unmade.empty() && !one.unmade.empty()) r.unmade = one.unmade;
    }
    if (!r.unmade.empty()) return r;
    const double n = samples_;
    for (const auto& [name, first] : each.front().figures) {
      double mean = 0, sq = 0;
      for (const Run& one : each) mean += one.figures.at(name).value / n;
      for (const Run& one : each) sq += std::pow(one.figures.at(name).value - mean, 2);
      r.figures[name] = {mean, std::sqrt(sq / (n - 1) / n), true};
    }
    return r;
  }
  Run sample(const scenario::ContactParameters& c, int k) const {
    if (auto v = find(key_of(c, k))) return from_values(*v);
    scenario::Calibration trial = cal_;
    trial.contact = c;
    trial.lab_seed = cal_.lab_seed + k;
    scenario::LabSetup setup = scenario::lab_setup_from(trial);
    setup.threads = threads_;
    const auto t0 = std::chrono::steady_clock::now();
    Run r;
    try {
      r.figures = scenario::run_soil_lab(setup, plan_, wanted_);
    } catch (const scenario::PreparationOutOfReach& e) {
      r.unmade = e.what();
    } catch (const dem::InstabilityError& e) {
      r.unmade = e.what();
      r.unstable = true;
    }
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    store(key_of(c, k), to_values(r));
    return r;
  }
  // The screen's jobs: each set's samples apart, so that the ranks share them.
  int count() const override { return static_cast<int>(screen_.size()) * samples_; }
  void run(int job) override { (void)sample(set(job), job % samples_); }
  const scenario::ContactParameters& set(int job) const { return screen_.at(static_cast<std::size_t>(job / samples_)); }

 private:
  std::string key(int job) const override { return key_of(set(job), job % samples_); }
  std::string key_of(const scenario::ContactParameters& c, int k) const {
    std::string wanted;
    for (const auto& w : wanted_) {
      if (!wanted.empty()) wanted += ',';
      wanted += w;
    }
    return scenario::cache_key({{"kind", "soil-lab/1"},
                                {"fidelity", scenario::describe(scenario::fidelity_preset(cal_.fidelity))},
                                {"particle_density_kg_per_m3", scenario::key_number(cal_.particle_density_kg_per_m3)},
                                {"lab_size", cal_.lab_size},
                                {"preparation", cal_.bed_preparation},
                                {"seed", std::to_string(cal_.lab_seed + k)},
                                {"strength_test", plan_.strength_test},
                                {"normal_stresses_kPa", numbers_text(plan_.normal_stresses_kPa)},
                                {"confining_kPa", numbers_text(plan_.confining_kPa)},
                                {"figures", wanted},
                                {"contact", scenario::contact_text(c)},
                                {"engine", DRAFTLAB_VERSION},
                                {"model_source", scenario::model_source_id()}});
  }
  // A figure's value under its name, its standard error (when it has one) under NAME:se.
  static std::map<std::string, double> to_values(const Run& r) {
    std::map<std::string, double> v{{"wall_s", r.wall_s}};
    // 1: its bed could not be made; 2: its simulation was unstable (the message is not kept).
    if (!r.unmade.empty()) v["unmade"] = r.unstable ? 2 : 1;
    for (const auto& [name, f] : r.figures) {
      v["figure:" + name] = f.value;
      if (f.has_standard_error) v["figure:" + name + ":se"] = f.standard_error;
    }
    return v;
  }
  static Run from_values(const std::map<std::string, double>& v) {
    Run r;
    r.wall_s = v.at("wall_s");
    if (const auto u = v.find("unmade"); u != v.end()) {
      r.unstable = u->second == 2;
      r.unmade = r.unstable ? "simulation unstable (cached; the first attempt's log says where)"
                            : "its bed could not be made (cached; the first attempt's log says why)";
    }
    for (const auto& [k, x] : v) {
      if (k.rfind("figure:", 0) != 0 || k.ends_with(":se")) continue;
      const std::string name = k.substr(7);
      scenario::Figure f{x, 0, false};
      if (const auto se = v.find(k + ":se"); se != v.end()) f.standard_error = se->second, f.has_standard_error = true;
      r.figures[name] = f;
    }
    return r;
  }
  scenario::Calibration cal_;
  scenario::SoilLabPlan plan_;
  std::set<std::string> wanted_;
  int threads_;
  int samples_;
  std::vector<scenario::ContactParameters> screen_;
};

std::string describe_run(const scenario::ContactParameters& c) {
  char buf[128];
  if (c.normal_law == "eepa")
    std::snprintf(buf, sizeof buf, "k_adh %g e %g mu_s %g mu_r %g", c.eepa_adhesive_stiffness, c.restitution,
                  c.static_friction, c.rolling_friction);
  else
    std::snprintf(buf, sizeof buf, "gamma %g e %g mu_s %g mu_r %g", c.surface_energy_J_per_m2, c.restitution,
                  c.static_friction, c.rolling_friction);
  return buf;
}

}  // namespace

int cmd_calibrate_soil(const QStringList& args) {
  QCommandLineParser p;
  p.addOption({"targets", "CSV target,value,uncertainty[,source] (e.g. data/thesis/soil_targets.csv)", "file"});
  p.addOption({"out", "calibration file to write (read by predict --calibration and soiltest)", "file",
               "soil-calibration.txt"});
  p.addOption({"json", "write the target table and every run as JSON here", "file"});
  p.addOption({"fidelity", "check (a small bin: tests, install checks), fast (coarse, quick) or thesis", "name", "fast"});
  p.addOption({"lab-size", "standard or small", "name", "standard"});
  p.addOption({"strength-test", "the test c and phi come from: triaxial (as the thesis) or shear", "name", "triaxial"});
  p.addOption({"normal-stresses", "shear: normal stresses in kPa", "list", "10,20,40"});
  p.addOption({"confining", "triaxial: confining pressures in kPa", "list", "10,20,40"});
  p.addOption({"preparation", "the bed's: none, density:KG_PER_M3 or stress:KPA (default: the bulk density "
                              "target's density when there is one, else none)", "text"});
  p.addOption({"particle-density", "the particles' density (default: the bulk density target / --solid-fraction, "
                                   "else 1818)", "kg_per_m3"});
  p.addOption({"solid-fraction", "the solid fraction the bed is planned at when the particle density is derived "
                                 "from the bulk density target", "fraction", "0.6"});
  p.addOption({"start", "start ADHESION,E,MU_S,MU_R: ADHESION the surface energy in J/m2 (hertz; default thesis "
                        "Table 5.10, 5,0.2,0.4,0.06) or the EEPA adhesive stiffness in N/m^1.5 (eepa; default "
                        "20000,0.2,0.4,0.06)", "list"});
  p.addOption({"normal-law", "the soil's normal law searched: hertz (Hertz-Mindlin + JKR) or eepa (elasto-plastic "
                             "adhesive: its adhesive stiffness searched in place of the surface energy)", "name", "hertz"});
  p.addOption({"plasticity-ratio", "eepa: lambda_p in [0, 1), kept through the search", "ratio", "0.5"});
  p.addOption({"constant-pull-off-n", "eepa: the constant pull-off force f0 in N, kept through the search", "N", "0"});
  p.addOption({"screen", "space-filling points run before the optimiser (the start included)", "n", "8"});
  p.addOption({"max-runs", "most simulations (each: every test the targets need)", "n", "30"});
  p.addOption({"seed", "the samples' factory seed", "n", "1"});
  p.addOption({"samples", "lab samples per parameter set (seeds SEED, SEED+1, ...), their figures averaged: a "
                          "small lab's c and phi scatter from sample to sample", "n", "1"});
  p.addOption({"threads", "OpenMP threads (0: the default)", "n", "0"});
  p.addOption({"cache",
               "keep each run's figures in this folder, so that a rerun resumes and the ranks of mpirun share "
               "the screen (needed with several ranks)",
               "dir"});
  int status = 0;
  if (!parse_or_exit(p, args,
                     "Calibrate the DEM soil on lab targets (bulk density, cone index, cohesion, friction angle, angle "
                     "of repose, each with its uncertainty): a screen, then Nelder-Mead over surface energy (or EEPA's "
                     "adhesive stiffness), static and rolling friction, the figures from the virtual lab tests (soiltest). Writes a calibration "
                     "file and prints every target against what the calibrated soil gives. The draft is never a "
                     "target.",
                     status))
    return status;
  return guarded("calibrate soil", [&] {
    const std::clock_t cpu0 = std::clock();
    const auto wall0 = std::chrono::steady_clock::now();
    const std::string targets_file = to_std(required_value(p, "targets"));
    const auto targets = scenario::read_soil_targets(targets_file);
    std::set<std::string> wanted;
    const scenario::SoilTarget* density_target = nullptr;
    for (const auto& t : targets) {
      wanted.insert(t.name);
      if (t.name == "bulk_density_kg_per_m3") density_target = &t;
    }
    scenario::Calibration cal;
    cal.format_version = 2;
    cal.fidelity = to_std(p.value("fidelity"));
    (void)scenario::fidelity_preset(cal.fidelity);  // checks the name
    cal.lab_size = to_std(p.value("lab-size"));
    (void)scenario::lab_geometry(cal.lab_size);
    cal.strength_test = to_std(p.value("strength-test"));
    if (cal.strength_test != "triaxial" && cal.strength_test != "shear")
      throw InputError({.field = "--strength-test"}, "'" + cal.strength_test + "' is not triaxial or shear");
    cal.normal_stresses_kPa = stress_list(p, "normal-stresses");
    cal.confining_kPa = stress_list(p, "confining");
    const double phi = number_value(p, "solid-fraction");
    if (!(phi > 0.3 && phi < 0.75)) throw InputError({.field = "--solid-fraction"}, "must lie in (0.3, 0.75)");
    if (p.isSet("particle-density")) {
      cal.particle_density_kg_per_m3 = number_value(p, "particle-density");
      if (!(cal.particle_density_kg_per_m3 > 0 && cal.particle_density_kg_per_m3 < 20000))
        throw InputError({.field = "--particle-density"}, "must lie in (0, 20000) kg/m3");
    } else if (density_target) {
      cal.particle_density_kg_per_m3 = density_target->value / phi;
    }
    if (p.isSet("preparation")) {
      cal.bed_preparation = to_std(p.value("preparation"));
      (void)scenario::parse_preparation(cal.bed_preparation);
    } else if (density_target) {
      cal.bed_preparation = "density:" + scenario::key_number(density_target->value);
    }
    const double seed = number_value(p, "seed");
    if (!(seed >= 0 && seed == std::floor(seed) && seed < 1e15)) throw InputError({.field = "--seed"}, "must be a whole number >= 0");
    cal.lab_seed = static_cast<long>(seed);
    scenario::SoilCalibrationSearch search;
    const std::string law = to_std(p.value("normal-law"));
    if (law != "hertz" && law != "eepa") throw InputError({.field = "--normal-law"}, "'" + law + "' is not hertz or eepa");
    search.start = parse_contact(p.isSet("start") ? to_std(p.value("start")) : law == "eepa" ? "20000,0.2,0.4,0.06" : "5,0.2,0.4,0.06");
    if (law == "eepa") {
      search.start.normal_law = "eepa";
      search.start.eepa_adhesive_stiffness = search.start.surface_energy_J_per_m2;
      search.start.surface_energy_J_per_m2 = 0;
      search.start.eepa_plasticity_ratio = number_value(p, "plasticity-ratio");
      if (!(search.start.eepa_plasticity_ratio >= 0 && search.start.eepa_plasticity_ratio < 1))
        throw InputError({.field = "--plasticity-ratio"}, "must lie in [0, 1)");
      search.start.eepa_constant_pull_off_N = number_value(p, "constant-pull-off-n");
      if (!(search.start.eepa_constant_pull_off_N >= 0)) throw InputError({.field = "--constant-pull-off-n"}, "must be >= 0");
    } else if (p.isSet("plasticity-ratio") || p.isSet("constant-pull-off-n")) {
      throw InputError({.field = p.isSet("plasticity-ratio") ? "--plasticity-ratio" : "--constant-pull-off-n"},
                       "is an eepa setting: give --normal-law eepa");
    }
    search.screen = static_cast<int>(number_value(p, "screen"));
    search.max_simulations = static_cast<int>(number_value(p, "max-runs"));
    if (search.max_simulations < 1) throw InputError({.field = "--max-runs"}, "must be at least 1");
    if (search.screen < 1) throw InputError({.field = "--screen"}, "must be at least 1");
    const int threads = static_cast<int>(number_value(p, "threads"));
    if (team().size() > 1 && !p.isSet("cache"))
      throw InputError({.field = "--cache"}, "several ranks share the screen's runs through --cache DIR (a folder "
                                             "every rank sees)");
    std::optional<std::filesystem::path> cache_dir;
    if (p.isSet("cache")) cache_dir = to_std(p.value("cache"));
    const double samples = number_value(p, "samples");
    if (!(samples >= 1 && samples <= 100 && samples == std::floor(samples)))
      throw InputError({.field = "--samples"}, "must be a whole number in [1, 100]");
    SoilLabRuns lab_runs(cal, wanted, threads, static_cast<int>(samples), cache_dir, scenario::soil_screen(search));
    if (team().size() > 1) {
      // The screen on every rank; rank 0 then searches on, reading the screen from the cache.
      const auto shared = share_jobs(lab_runs, "soil", [&](int j) { return describe_run(lab_runs.set(j)); });
      if (!team().root()) return 0;
      print_rank_reports(stderr, "soil", shared);
    }

    int run_no = 0;
    auto lab = [&](const scenario::ContactParameters& c) {
      ++run_no;
      const SoilLabRuns::Run r = lab_runs.result(c);
      std::string figs;
      for (const auto& [n, fig] : r.figures) {
        char one[96];
        std::snprintf(one, sizeof one, " %s %.4g", n.c_str(), fig.value);
        figs += one;
      }
      if (!r.unmade.empty()) figs = " not made: " + r.unmade;
      std::fprintf(stderr, "run %d: %s ->%s (%.0f s)\n", run_no, describe_run(c).c_str(), figs.c_str(), r.wall_s);
      if (!r.unmade.empty()) throw scenario::LabRunNotMade(r.unmade);
      return r.figures;
    };
    const scenario::SoilCalibrationOutcome outcome = scenario::calibrate_soil(lab, targets, search);

    cal.contact = outcome.best;
    cal.method = "soil-lab (screen + nelder-mead)";
    cal.simulations = static_cast<int>(outcome.runs.size());
    cal.engine_version = DRAFTLAB_VERSION;
    if (const auto it = outcome.figures.find("repose_angle_deg"); it != outcome.figures.end()) {
      for (const auto& t : targets)
        if (t.name == "repose_angle_deg") cal.target_angle_deg = t.value;
      cal.measured_angle_deg = std::clamp(it->second.value, 0.0, 90.0);
    }
    const auto lines = scenario::table_lines(outcome.table);
    cal.comments.push_back("targets: " + targets_file);
    if (samples > 1)
      cal.comments.push_back("figures: the mean of " + std::to_string(static_cast<int>(samples)) + " lab samples (seeds " +
                             std::to_string(cal.lab_seed) + " to " + std::to_string(cal.lab_seed + static_cast<long>(samples) - 1) +
                             "); soiltest on this file runs seed " + std::to_string(cal.lab_seed) + " alone");
    for (const auto& l : lines) cal.comments.push_back(l);
    cal.comments.push_back(outcome.statement);
    const std::string out = to_std(p.value("out"));
    scenario::write_calibration(out, cal);
    for (const auto& l : lines) std::printf("%s\n", l.c_str());
    std::printf("%s\ncalibration (%d simulations, %s fidelity, %s lab) written to %s\n", outcome.statement.c_str(),
                cal.simulations, cal.fidelity.c_str(), cal.lab_size.c_str(), out.c_str());
    const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::printf("cost: %.1f s CPU, %.1f s wall\n", cpu_s, wall_s);
    if (p.isSet("json")) {
      JsonWriter j;
      j.begin_object()
          .field("targets_file", targets_file)
          .field("calibration_file", out)
          .field("fidelity", cal.fidelity)
          .field("lab_size", cal.lab_size)
          .field("strength_test", cal.strength_test)
          .field("preparation", cal.bed_preparation)
          .field("particle_density_kg_per_m3", cal.particle_density_kg_per_m3)
          .field("normal_law", cal.contact.normal_law)
          .field("surface_energy_J_per_m2", cal.contact.surface_energy_J_per_m2)
          .field("restitution", cal.contact.restitution)
          .field("static_friction", cal.contact.static_friction)
          .field("rolling_friction", cal.contact.rolling_friction);
      if (cal.contact.normal_law == "eepa")
        j.field("eepa_adhesive_stiffness", cal.contact.eepa_adhesive_stiffness)
            .field("eepa_plasticity_ratio", cal.contact.eepa_plasticity_ratio)
            .field("eepa_constant_pull_off_N", cal.contact.eepa_constant_pull_off_N);
      j.field("best_run", outcome.best_run).field("samples", static_cast<int>(samples)).key("table");
      scenario::add_table(j, outcome.table);
      j.field("statement", outcome.statement).key("runs").begin_array();
      for (const auto& r : outcome.runs) {
        const bool eepa = r.contact.normal_law == "eepa";
        j.begin_object()
            .field(eepa ? "eepa_adhesive_stiffness" : "surface_energy_J_per_m2",
                   eepa ? r.contact.eepa_adhesive_stiffness : r.contact.surface_energy_J_per_m2)
            .field("static_friction", r.contact.static_friction)
            .field("rolling_friction", r.contact.rolling_friction)
            .field("objective", r.objective)
            .field("unmade", r.unmade)
            .key("figures");
        add_figures(j, r.figures);
        j.end_object();
      }
      j.end_array().field("cpu_s", cpu_s).field("wall_s", wall_s).end_object();
      write_file_replacing(to_std(p.value("json")), j.str() + "\n");
    }
    return 0;
  });
}

}  // namespace draftlab::app

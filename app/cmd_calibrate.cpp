
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include "command.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/dist/share.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/repose.hpp"

namespace draftlab::app {

namespace {

std::string describe_parameters(const scenario::ContactParameters& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "surface_energy=%g J/m2 restitution=%g static_friction=%g rolling_friction=%g",
                p.surface_energy_J_per_m2, p.restitution, p.static_friction, p.rolling_friction);
  return buf;
}

scenario::ContactParameters parse_start(const std::string& text) {
  double v[4];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4)
    throw InputError({.field = "--start"}, "expected GAMMA,E,MU_S,MU_R, got '" + text + "'");
  return {v[0], v[1], v[2], v[3]};
}

// A grid run's result in the prediction cache (--cache): the angle and what its log line shows,
// keyed by every input that shapes it, so that a rerun resumes and mpirun's ranks share the grid.
class ReposeRuns : public CachedJobs {
 public:
  ReposeRuns(const scenario::Fidelity& f, std::optional<std::filesystem::path> dir,
             std::vector<scenario::ContactParameters> sets, scenario::ReposeOptions o)
      : CachedJobs(std::move(dir)), fidelity_(f), sets_(std::move(sets)), options_(std::move(o)) {}
  // The result, from the cache when it is there (and stored there when simulated).
  scenario::ReposeResult result(const scenario::ContactParameters& c) const {
    if (auto v = find(key_of(c))) return from_values(*v);
    const scenario::ReposeResult r = scenario::run_repose(fidelity_, c, options_);
    store(key_of(c), to_values(r));
    return r;
  }
  int count() const override { return static_cast<int>(sets_.size()); }
  void run(int job) override { (void)result(set(job)); }
  const scenario::ContactParameters& set(int job) const { return sets_.at(static_cast<std::size_t>(job)); }
  scenario::ReposeOptions& options() { return options_; }

 private:
  std::string key(int job) const override { return key_of(set(job)); }
  std::string key_of(const scenario::ContactParameters& c) const {
    return scenario::cache_key({{"kind", "repose/1"},
                                {"fidelity", scenario::describe(fidelity_)},
                                {"repeats", std::to_string(fidelity_.repose_repeats)},
                                {"seed", std::to_string(options_.seed)},
                                {"contact", scenario::contact_text(c)},
                                {"engine", DRAFTLAB_VERSION},
                                {"model_source", scenario::model_source_id()}});
  }
  static std::map<std::string, double> to_values(const scenario::ReposeResult& r) {
    std::map<std::string, double> v{{"mean_deg", r.mean_deg},
                                    {"standard_error_deg", r.standard_error_deg},
                                    {"standing", r.standing ? 1.0 : 0.0},
                                    {"heaps", static_cast<double>(r.heaps.size())},
                                    {"wall_s", r.wall_s}};
    for (std::size_t k = 0; k < r.heaps.size(); ++k) {
      const std::string h = "heap" + std::to_string(k) + "_";
      v[h + "angle_deg"] = r.heaps[k].angle_deg;
      v[h + "standing"] = r.heaps[k].standing ? 1.0 : 0.0;
      v[h + "moving"] = r.heaps[k].moving ? 1.0 : 0.0;
      v[h + "sink_m_per_s"] = r.heaps[k].sink_m_per_s;
      v[h + "particles"] = static_cast<double>(r.heaps[k].particles);
    }
    return v;
  }
  static scenario::ReposeResult from_values(const std::map<std::string, double>& v) {
    scenario::ReposeResult r;
    r.mean_deg = v.at("mean_deg");
    r.standard_error_deg = v.at("standard_error_deg");
    r.standing = v.at("standing") != 0;
    r.wall_s = v.at("wall_s");
    r.heaps.resize(static_cast<std::size_t>(v.at("heaps")));
    for (std::size_t k = 0; k < r.heaps.size(); ++k) {
      const std::string h = "heap" + std::to_string(k) + "_";
      r.heaps[k].angle_deg = v.at(h + "angle_deg");
      r.heaps[k].standing = v.at(h + "standing") != 0;
      r.heaps[k].moving = v.at(h + "moving") != 0;
      r.heaps[k].sink_m_per_s = v.at(h + "sink_m_per_s");
      r.heaps[k].particles = static_cast<long>(v.at(h + "particles"));
    }
    return r;
  }
  scenario::Fidelity fidelity_;
  std::vector<scenario::ContactParameters> sets_;
  scenario::ReposeOptions options_;
};

}  // namespace

int cmd_calibrate_soil(const QStringList& args);  // cmd_calibrate_soil.cpp

int cmd_calibrate(const QStringList& args) {
  // `calibrate soil` has its own options (targets, lab tests).
  if (args.size() > 1 && args[1] == "soil") {
    QStringList rest = args;
    rest.removeAt(1);
    rest[0] = "calibrate soil";
    return cmd_calibrate_soil(rest);
  }
  QCommandLineParser p;
  p.addPositionalArgument("test", "the calibration test: repose (the angle of repose) or soil (lab targets: "
                                  "draftlab calibrate soil --help)");
  p.addOption({"target", "target angle of repose in degrees (thesis Table 5.1: 34)", "deg"});
  p.addOption({"grid", "run the thesis's Appendix C grid (94 runs) instead of the optimiser"});
  p.addOption({"appendix-c",
               "the Appendix C table for --grid (default thesis_appendix_c_calibration.csv in share/draftlab/thesis, "
               "or $DRAFTLAB_DATA_DIR)",
               "file"});
  p.addOption({"grid-out", "with --grid: CSV of every run beside the thesis's angle", "file"});
  p.addOption({"cache",
               "with --grid: keep each run's angle in this folder, so that a rerun resumes and the ranks of "
               "mpirun share the grid (needed with several ranks)",
               "dir"});
  p.addOption({"out", "calibration file to write (read by predict --calibration)", "file", "dem-calibration.txt"});
  p.addOption({"fidelity", "check (a small bin: tests, install checks), fast (coarse, quick) or thesis", "name", "fast"});
  p.addOption({"start", "start of the search GAMMA,E,MU_S,MU_R (default thesis Table 5.10: 5,0.2,0.4,0.06)",
               "list", "5,0.2,0.4,0.06"});
  p.addOption({"max-runs", "most simulations the optimiser may use", "n", "30"});
  p.addOption({"tolerance", "accept an angle within this many degrees of the target", "deg", "0.5"});
  p.addOption({"threads", "OpenMP threads (0: the default)", "n", "0"});
  p.addOption({"write-best", "when no run comes within the tolerance, still write the run nearest the target "
                              "(the file says so) and exit 0"});
  p.addOption({"repeats", "heaps averaged per parameter set (default: the fidelity's; fast 4, thesis 1)", "n"});
  QString test;
  int status = 0;
  if (!parse_named_or_exit(p, args,
                     "Calibrate the DEM soil by the angle of repose: find surface energy, restitution, static and "
                     "rolling friction that give the target angle, with an optimiser (default) or the thesis's "
                     "Appendix C grid, and write a calibration file.",
                     test, status))
    return status;
  return guarded("calibrate", [&] {
    if (test != "repose")
      throw InputError({.field = "test"}, "unknown calibration test '" + to_std(test) +
                                              "': draftlab calibrate repose --target DEG, or draftlab calibrate soil --targets FILE");
    const double target = number_value(p, "target");
    if (!(target > 0 && target < 90)) throw InputError({.field = "--target"}, "the angle must lie in (0, 90) deg");
    const double tolerance = number_value(p, "tolerance");
    if (!(tolerance > 0)) throw InputError({.field = "--tolerance"}, "must be positive");
    const int max_runs = static_cast<int>(number_value(p, "max-runs"));
    if (max_runs < 1) throw InputError({.field = "--max-runs"}, "must be at least 1");
    scenario::Fidelity fidelity = scenario::fidelity_preset(to_std(p.value("fidelity")));
    if (p.isSet("repeats")) {
      const double n = number_value(p, "repeats");
      if (!(n >= 1 && n <= 1000 && n == std::floor(n))) throw InputError({.field = "--repeats"}, "must be a whole number in [1, 1000]");
      fidelity.repose_repeats = static_cast<int>(n);
    }
    const std::string out = to_std(p.value("out"));
    scenario::ReposeOptions ro;
    ro.threads = static_cast<int>(number_value(p, "threads"));
    // With several ranks, rank 0 draws the grid's one line instead (ranks.hpp).
    const ProgressLine status_line(team().size() == 1 ? stderr : nullptr);
    if (p.isSet("cache") && !p.isSet("grid"))
      throw InputError({.field = "--cache"}, "keeps the runs of --grid (the optimiser's runs follow each other)");
    if (team().size() > 1 && !(p.isSet("grid") && p.isSet("cache")))
      throw InputError({.field = p.isSet("grid") ? "--cache" : "--grid"},
                       "several ranks share the runs of --grid through --cache DIR (a folder every rank sees); "
                       "run the optimiser without mpirun");
    std::vector<scenario::GridRow> grid;
    if (p.isSet("grid"))
      grid = scenario::read_appendix_c(
          p.isSet("appendix-c") ? to_std(p.value("appendix-c")) : data_file("thesis_appendix_c_calibration.csv", "appendix-c"));
    std::vector<scenario::ContactParameters> sets;
    for (const auto& row : grid) sets.push_back(row.parameters);
    std::optional<std::filesystem::path> cache_dir;
    if (p.isSet("cache")) cache_dir = to_std(p.value("cache"));
    ReposeRuns runs(fidelity, cache_dir, sets, ro);
    if (team().size() > 1) {
      const auto shared = share_jobs(runs, "repose", [&](int j) { return describe_parameters(runs.set(j)); });
      if (!team().root()) return 0;  // its runs are in the cache; rank 0 writes
      print_rank_reports(stderr, "repose", shared);
    }
    int run_no = 0;
    auto angle_of = [&](const scenario::ContactParameters& c) {
      ++run_no;
      if (status_line.drawing())
        runs.options().progress = [&](double f) {
          char text[64];
          std::snprintf(text, sizeof text, "run %d: %3d%%", run_no, static_cast<int>(f * 100));
          status_line.show(text);
        };
      const scenario::ReposeResult r = runs.result(c);
      std::string heaps;
      for (const auto& h : r.heaps) {
        char one[64];
        if (h.standing)
          std::snprintf(one, sizeof one, "standing");
        else if (h.moving)  // the fitted figure is of a moment of the collapse, so it is not the angle
          std::snprintf(one, sizeof one, "moving (%.1f mm/s)", h.sink_m_per_s * 1000);
        else
          std::snprintf(one, sizeof one, "%.1f", h.angle_deg);
        if (!heaps.empty()) heaps += ' ';
        heaps += one;
      }
      std::fprintf(stderr, "%srun %d: %s -> %.2f deg (standard error %.2f over %zu heaps: %s; %ld particles each, %.0f s)\n",
                   status_line.clear_prefix(), run_no, describe_parameters(c).c_str(), r.mean_deg, r.standard_error_deg,
                   r.heaps.size(), heaps.c_str(), r.heaps.front().particles, r.wall_s);
      return r.mean_deg;
    };

    scenario::Calibration cal;
    cal.target_angle_deg = target;
    cal.fidelity = fidelity.name;
    cal.engine_version = DRAFTLAB_VERSION;
    if (p.isSet("grid")) {
      const auto& rows = grid;
      std::string csv = scenario::grid_csv_header();
      const auto outcome = scenario::calibrate_grid(angle_of, rows, target, [&](const scenario::GridRun& run) {
        const std::string row_text = scenario::grid_csv_line(run);
        csv += row_text;
        std::fputs(row_text.c_str(), stdout);
      });
      cal.contact = outcome.best;
      cal.measured_angle_deg = outcome.angle_deg;
      cal.method = "grid";
      cal.simulations = static_cast<int>(rows.size());
      if (p.isSet("grid-out")) {
        write_file_replacing(to_std(p.value("grid-out")), csv);
      }
    } else {
      scenario::CalibrationSearch s;
      s.start = parse_start(to_std(p.value("start")));
      s.target_deg = target;
      s.tolerance_deg = tolerance;
      s.max_simulations = max_runs;
      const auto outcome = scenario::calibrate_repose(angle_of, s);
      cal.contact = outcome.best;
      cal.measured_angle_deg = outcome.angle_deg;
      cal.method = "nelder-mead";
      cal.simulations = static_cast<int>(outcome.runs.size());
      if (!outcome.converged) {
        const bool write_best = p.isSet("write-best");
        std::fprintf(stderr,
                     "calibrate: no run within %.2f deg of %.2f deg after %d simulations; best %.2f deg (%s). %s\n",
                     tolerance, target, cal.simulations, outcome.angle_deg, describe_parameters(outcome.best).c_str(),
                     write_best ? "Writing that run (--write-best): NOT the target angle."
                                : "No calibration file written (--write-best writes the nearest run).");
        if (!write_best) return kExitFailure;
        char note[200];
        std::snprintf(note, sizeof note, "NOT CONVERGED: no run within %g deg of the target; the run nearest it",
                      tolerance);
        cal.note = note;
      }
    }
    scenario::write_calibration(out, cal);
    std::printf("calibration: %s -> %.2f deg (target %.2f, %s, %d simulations, %s fidelity) written to %s\n",
                describe_parameters(cal.contact).c_str(), cal.measured_angle_deg, target, cal.method.c_str(),
                cal.simulations, cal.fidelity.c_str(), out.c_str());
    return 0;
  });
}

}  // namespace draftlab::app

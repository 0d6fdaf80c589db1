#include "model_catalogue.hpp"


#include <cmath>
#include <set>

#include "command.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/models/soil_file.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/soil_bin.hpp"

namespace draftlab::app {

namespace {

// The engine's throughput on this class of machine, quiet, one thread, in the sphere-steps this
// estimate plans (the planned fill's spheres, the steps below): a `check` predict from cold took 32 s
// for its bed (1.1e8 planned) and 6 s for a 5 km/h pass (5.5e7), with the JKR law's tabulated solve
// (docs/studies/2026-12-22-time-step-rule.md). For planning, not a measurement of this run.
constexpr double kBedSphereStepsPerCpuS = 3.4e6;
constexpr double kPassSphereStepsPerCpuS = 9.0e6;
// The steps a bed and a pass take per step of the preset's length: every loaded step is kept within
// the contacts' stable step (keep_step_stable); measured at `check`, rake 45, 15 cm
// (docs/studies/2026-12-22-time-step-rule.md). Deeper beds and tines are stiffer: a floor, not a bound.
constexpr double kBedStepsPerPresetStep = 2.7;
constexpr double kPassStepsPerPresetStep = 2.8;

scenario::DemModelOptions dem_options_from(const QCommandLineParser& p) {
  scenario::DemModelOptions o;
  o.fidelity = to_std(p.value("fidelity"));
  if (p.isSet("calibration")) o.calibration = to_std(p.value("calibration"));
  o.cache_dir = to_std(p.value("cache"));
  if (p.optionNames().contains("vtk") && p.isSet("vtk")) o.vtk_dir = to_std(p.value("vtk"));
  if (p.optionNames().contains("tine-stl") && p.isSet("tine-stl")) o.tine_stl = to_std(p.value("tine-stl"));
  o.threads = static_cast<int>(number_value(p, "threads"));
  if (p.isSet("beds")) o.beds = static_cast<int>(integer_value(p, "beds", 1, 100));
  if (p.isSet("steady-drift")) o.steady_drift_fraction = number_value(p, "steady-drift", 1e-6, 1);
  if (p.isSet("layer-depth-cm") != p.isSet("layer-strength-ratio"))
    throw InputError({"", std::nullopt, p.isSet("layer-depth-cm") ? "--layer-strength-ratio" : "--layer-depth-cm"},
                     "a layer needs both --layer-depth-cm and --layer-strength-ratio");
  if (p.isSet("layer-depth-cm"))
    o.layer = scenario::DemModelOptions::Layer{number_value(p, "layer-depth-cm", 0.1, 1000),
                                               number_value(p, "layer-strength-ratio", 0.01, 100)};
  if (p.isSet("tool-adhesion-kpa")) o.tool_adhesion_kPa = number_value(p, "tool-adhesion-kpa", 0, 1000);
  o.notes = stderr;
  if (o.threads < 0) throw InputError({"", std::nullopt, "--threads"}, "must be 0 (the default) or more");
  // With several ranks, rank 0 draws the study's one line instead (ranks.hpp).
  o.progress = team().size() == 1 ? dem_progress_line(stderr) : scenario::DemProgressCallback{};
  if (o.vtk_dir && team().size() > 1)
    throw InputError({"", std::nullopt, "--vtk"}, "frames are written by one rank: run without mpirun");
  o.engine_version = DRAFTLAB_VERSION;
  return o;
}

std::string duration_text(double s) {
  char buf[64];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

}  // namespace

void add_model_options(QCommandLineParser& p, const std::string& default_model, bool dem_outputs) {
  const std::string names = models::analytical_models().names();
  if (default_model.empty())
    p.addOption({"model", QString::fromStdString("model: " + names), "name"});
  else
    p.addOption({"model",
                 QString::fromStdString("model: " + names + " (default " + default_model + ", = " +
                                        models::kDefaultAnalyticalModel + ")"),
                 "name", QString::fromStdString(default_model)});
  p.addOption({"soil",
               "soil parameters as key,value CSV (docs/reference/formats.md); default the thesis's Table 5.1 (the DEM ignores it)",
               "file"});
  p.addOption({"fidelity", "dem: check (a small bin, not converged: install checks), fast (coarse, quick) or thesis (the thesis's bin and particles)", "name", "fast"});
  p.addOption({"calibration", "dem: calibration file from `draftlab calibrate repose` (default thesis Table 5.10)",
               "file"});
  p.addOption({"cache", "dem: folder of cached beds and results (a rerun resumes from it)", "dir", "dem-cache"});
  p.addOption({"threads", "dem: OpenMP threads (0: the default)", "n", "0"});
  p.addOption({"beds", "dem: beds per treatment, the draft their mean (default: the preset's; fast 2)", "n"});
  p.addOption({"steady-drift",
               "dem: the largest drift of the measuring stretch (last third against first, as a fraction) that "
               "counts as a steady draft (default: the preset's; fast 0.25, check 0.5)",
               "fraction"});
  p.addOption({"estimate-cost", "dem: say what the simulations would cost, then stop without running them"});
  p.addOption({"layer-depth-cm", "dem: a layered bed: below this depth the soil bonds --layer-strength-ratio times as strongly",
               "cm"});
  p.addOption({"layer-strength-ratio", "dem: the layer's bond (surface energy) over the soil's", "ratio"});
  p.addOption({"tool-adhesion-kpa", "dem: soil-tine adhesion on the tool face (a soil-tine surface energy)", "kPa"});
  if (dem_outputs) {
    p.addOption({"vtk", "dem: write ParaView frames of each treatment under this folder", "dir"});
    p.addOption({"tine-stl",
                 "dem: any tine as a closed STL surface in metres (tip at the origin, travel +x, z up, "
                 "mid-plane y = 0)",
                 "file"});
  }
}

models::ModelRegistry model_catalogue(const QCommandLineParser& p) {
  auto registry = models::analytical_models();
  models::ModelInputs dem_inputs;
  dem_inputs.soil = {};  // the bed's particles and contact parameters are its soil
  dem_inputs.working_depth = true;
  dem_inputs.other = "the contact parameters of --calibration (default thesis Table 5.10) and --fidelity's bed";
  dem_inputs.simulation = true;
  registry.add(
      "dem", "discrete element model of the tine in a soil bin (dem/scenario)",
      [&p] { return std::make_unique<scenario::DemDraftModel>(dem_options_from(p)); }, dem_inputs);
  return registry;
}

SelectedModel select_model(const QCommandLineParser& p, const std::string& name, const char* command,
                           std::FILE* notes) {
  const auto registry = model_catalogue(p);
  const auto& entry = registry.entry(name);
  SelectedModel m;
  m.name = name;
  m.inputs = entry.inputs;
  if (p.isSet("soil")) {
    m.soil = models::read_soil_file(to_std(p.value("soil")));
    if (entry.inputs.soil.empty() && notes)
      std::fprintf(notes, "draftlab %s: note: %s ignores --soil (it reads %s)\n", command, name.c_str(),
                   entry.inputs.other.c_str());
  }
  m.model = registry.make(name);
  m.dem = dynamic_cast<const scenario::DemDraftModel*>(m.model.get());
  if (m.dem) m.dem_options = dem_options_from(p);
  m.estimate_only = p.isSet("estimate-cost");
  return m;
}

std::vector<Treatment> distinct_treatments(const std::vector<Treatment>& treatments) {
  std::set<std::string> seen;
  std::vector<Treatment> out;
  for (const auto& t : treatments)
    if (seen.insert(treatment_key(t, true) + "@" + std::to_string(t.working_depth_cm())).second) out.push_back(t);
  return out;
}

DemCost dem_cost(const std::string& fidelity, const std::vector<Treatment>& treatments, int soils,
                 std::optional<int> beds_per_soil) {
  const scenario::Fidelity f = scenario::fidelity_preset(fidelity);
  const double spheres = static_cast<double>(scenario::planned_bed_particles(f)) * f.spheres_per_particle;
  const double dt = scenario::bed_time_step_s(f);
  // While the plate fills the bin, on average half the bed is in it.
  const double fill_s = f.fill_rate_per_s > 0 ? spheres / f.spheres_per_particle / f.fill_rate_per_s : 0.0;
  DemCost c;
  const int per_soil = beds_per_soil.value_or(f.beds);
  c.beds = soils * per_soil;
  c.bed_sphere_steps = kBedStepsPerPresetStep * spheres * (0.5 * fill_s + f.settle_time_s + f.relax_time_s) / dt;
  const auto distinct = distinct_treatments(treatments);
  c.treatments = static_cast<int>(distinct.size());
  for (const auto& t : distinct) {
    const double v = units::kph_to_m_per_s(t.speed_kph);
    if (!(v > 0)) continue;
    c.pass_sphere_steps +=
        kPassStepsPerPresetStep * per_soil * spheres * scenario::pass_length_m(f, units::cm_to_m(t.working_depth_cm())) / v / dt;
    c.passes += per_soil;
  }
  c.cpu_s = c.beds * c.bed_sphere_steps / kBedSphereStepsPerCpuS + c.pass_sphere_steps / kPassSphereStepsPerCpuS;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%d distinct treatment%s at fidelity %s: %d bed%s of %.0f spheres (%.2g sphere-steps each) and "
                "%d tine pass%s (%.2g sphere-steps), about %s of CPU if nothing is cached (at %.2g sphere-steps "
                "per CPU s in a bed, %.2g in a pass); cached results cost nothing",
                c.treatments, c.treatments == 1 ? "" : "s", f.name.c_str(), c.beds, c.beds == 1 ? "" : "s", spheres,
                c.bed_sphere_steps, c.passes, c.passes == 1 ? "" : "es", c.pass_sphere_steps,
                duration_text(c.cpu_s).c_str(), kBedSphereStepsPerCpuS, kPassSphereStepsPerCpuS);
  c.text = buf;
  return c;
}

bool announce_cost(const SelectedModel& m, const std::vector<Treatment>& treatments, const char* command,
                   std::FILE* to) {
  if (!m.inputs.simulation) return true;
  const auto distinct = distinct_treatments(treatments);
  if (m.dem) {
    m.dem->expect(static_cast<int>(distinct.size()));
    if (to)
      std::fprintf(to, "draftlab %s: dem: %s (cache %s)\n", command,
                   dem_cost(m.dem_options.fidelity, treatments, 1, m.dem_options.beds).text.c_str(), m.dem_options.cache_dir.c_str());
  } else if (to) {
    std::fprintf(to, "draftlab %s: %s: %zu simulations\n", command, m.name.c_str(), distinct.size());
  }
  return !m.estimate_only;
}

void report_cache_use(const SelectedModel& m, const char* command, std::FILE* to) {
  if (!m.dem || !to) return;
  const auto s = m.dem->stats();
  std::fprintf(to, "draftlab %s: dem: %d simulated, %d from the cache\n", command, s.computed, s.reused);
}

}  // namespace draftlab::app

#pragma once
// The one model catalogue every command uses (predict, loop, log, compare, study): the
// analytical models of analysis/models and the DEM tine scenario of dem/scenario, assembled here
// because the command line is where both are visible (analysis never links the DEM). One set of
// options selects a model and configures the DEM wherever a model is accepted.
#include <QCommandLineParser>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/core/treatment.hpp"
#include "draftlab/models/registry.hpp"
#include "draftlab/scenario/dem_model.hpp"

namespace draftlab::app {

// --model (default `default_model`, none when empty), --soil, and the DEM's --fidelity,
// --calibration, --cache, --threads, --estimate-cost; with `dem_outputs`, also --vtk and --tine-stl.
void add_model_options(QCommandLineParser& p, const std::string& default_model, bool dem_outputs = false);

// The analytical models and the DEM, configured from the parsed options.
models::ModelRegistry model_catalogue(const QCommandLineParser& p);

struct SelectedModel {
  std::string name;
  std::shared_ptr<const DraftModel> model;
  models::ModelInputs inputs;
  Soil soil;  // --soil, or the thesis's site
  const scenario::DemDraftModel* dem = nullptr;  // when the model is the DEM
  scenario::DemModelOptions dem_options;
  bool estimate_only = false;  // --estimate-cost: say the cost and run nothing
};

// The model --model names (or `name` when given). Says on `notes` when --soil is given to a
// model that ignores the Soil, instead of pretending it changed anything.
SelectedModel select_model(const QCommandLineParser& p, const std::string& name, const char* command,
                           std::FILE* notes = stderr);

// The DEM's cost for these treatments before anything runs, from the scenario's cost functions
// (planned bed particles, time step, pass length): sphere-steps of one bed and of each distinct
// treatment's pass, and CPU time at the engine's measured rate. Upper bound: cached results cost
// nothing. `soils`: the contact sets; each has `beds_per_soil` beds (default: the preset's), and
// every treatment is drawn through each of its soil's beds.
struct DemCost {
  int treatments = 0;
  int beds = 1;    // all soils together
  int passes = 0;  // treatments x beds per soil
  double bed_sphere_steps = 0;
  double pass_sphere_steps = 0;  // all passes together
  double cpu_s = 0;
  std::string text;
};
DemCost dem_cost(const std::string& fidelity, const std::vector<Treatment>& treatments, int soils = 1,
                 std::optional<int> beds_per_soil = std::nullopt);

// The distinct treatments (levels and working depth) among these.
std::vector<Treatment> distinct_treatments(const std::vector<Treatment>& treatments);

// For a simulation model: says the cost on `to` and tells the DEM how many treatments to
// expect (its progress display). Nothing for an analytical model. False when the user asked
// for the estimate only (--estimate-cost): the caller then stops, exit 0, having run nothing.
[[nodiscard]] bool announce_cost(const SelectedModel& m, const std::vector<Treatment>& treatments, const char* command,
                   std::FILE* to = stderr);
// After the runs: how many were simulated and how many came from the cache.
void report_cache_use(const SelectedModel& m, const char* command, std::FILE* to = stderr);

}  // namespace draftlab::app

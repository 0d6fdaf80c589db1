#pragma once
// The DEM tine scenario as a DraftModel, for `draftlab predict --model dem`: each treatment's
// draft is the mean over the pass's fixed measuring stretch of a tine drawn through each of the
// preset's beds (made once per soil and cached), averaged over the beds, with their spread and the
// shank's share; results are cached by treatment and every input that shapes them (preset, bin,
// tine geometry or the STL's bytes, contact parameters, engine source), so a rerun or an
// interrupted run resumes.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/fidelity.hpp"

namespace draftlab::scenario {

// Bumped when a change to the scenarios or the engine changes results, so old cache entries
// are not served.
inline constexpr const char* kScenarioVersion = "scenario/3";

// Where a study stands while a treatment is simulated, for a display the caller owns (app/'s
// progress line): the library reports, it never draws.
struct DemProgress {
  std::string label;   // "[dem 2/24] 5 km/h, rake 30, depth 15 cm"
  bool done = false;   // the treatment is finished: the wall times below are set
  int bed = 1;         // the bed made or run now, 1-based
  int beds = 1;
  std::string stage;   // the soil bin's stage ("fill", "settle", "tine", ...)
  double fraction = 0; // of the stage
  double elapsed_s = 0;                // since the study's first treatment
  std::optional<double> remaining_s;   // the study's, from the passes made so far (tine stage)
  std::optional<double> stage_left_s;  // the stage's, from its own pace (other stages)
  double wall_s = 0, bed_wall_s = 0, pass_wall_s = 0;  // the treatment's, when done
};
using DemProgressCallback = std::function<void(const DemProgress&)>;

// A pass whose draft over its measuring stretch is not steady (its thirds differ by more than the
// preset allows): no figure is made for it; a caller may report that treatment as not ready. The
// outcome is cached like a figure (the same inputs give the same pass), so a rerun or another rank
// is told at once.
struct UnsteadyDraft : PredictionNotReady {
  using PredictionNotReady::PredictionNotReady;
};

struct DemModelOptions {
  std::string fidelity = "fast";
  std::optional<std::filesystem::path> calibration;  // default: thesis Table 5.10's set
  std::filesystem::path cache_dir = "dem-cache";
  std::optional<std::filesystem::path> vtk_dir;      // one subfolder of frames per treatment
  std::optional<std::filesystem::path> tine_stl;     // any tine instead of the parametric one
  std::set<double> rakes_deg = {30, 45, 60, 75};     // the thesis's tines (thesis 4.2.1)
  std::optional<int> beds;                           // beds per treatment (default: the preset's)
  // The largest drift of the measuring stretch (last third against first, relative) that counts
  // as steady; default the preset's (Fidelity::steady_drift_fraction). Part of every result key.
  std::optional<double> steady_drift_fraction;
  // Effects the loop puts into the DEM (loop --simulate-effects): a layered bed whose soil below
  // depth_cm bonds strength_ratio times as strongly (surface energy), and soil-tine adhesion
  // (tool_surface_energy_for_adhesion_J_per_m2). Both are part of every cache key.
  struct Layer {
    double depth_cm = 0;
    double strength_ratio = 1;
  };
  std::optional<Layer> layer;
  std::optional<double> tool_adhesion_kPa;
  int threads = 0;
  DemProgressCallback progress;                      // called now and then while simulating, when set
  std::FILE* notes = nullptr;                        // notes (a cached result re-simulated for --vtk)
  std::string engine_version = "unknown";
};

// Cache counters, for reports and tests.
struct DemModelStats {
  int computed = 0;
  int reused = 0;
  double bed_wall_s = 0;   // making beds (0 when they came from the cache)
  double pass_wall_s = 0;  // the tine's passes
};

class DemDraftModel : public DraftModel {
 public:
  // Throws InputError for an unknown fidelity or a missing or malformed calibration file.
  explicit DemDraftModel(DemModelOptions options);
  ~DemDraftModel() override;
  std::string name() const override { return "dem"; }
  // InputError (field named) for a rake without a tine, a depth beyond the bed, a bad speed;
  // std::runtime_error when the draft reached no steady state (no number is made up).
  DraftPrediction predict(const Treatment& treatment, const Soil& soil) const override;
  // predict's checks of a treatment without a simulation (InputError naming the field), so that a
  // caller can refuse a whole study before its first bed.
  void check(const Treatment& treatment) const;
  // For the progress bar: how many distinct treatments the run will ask for.
  void expect(int treatments) const;
  DemModelStats stats() const;
  // For sharing a study among processes (app's ranks): the beds each treatment is drawn through,
  // bed `index` made into the cache (read back when it is there; a second maker waits for the
  // first), whether a treatment's result is in the cache, and the cache file that holds it.
  int beds() const;
  void make_bed(int index) const;
  bool cached(const Treatment& treatment) const;
  std::filesystem::path cache_entry(const Treatment& treatment) const;
  // "24 treatments: 20 simulated, 4 cached; done in 1234 s (beds 130 s, passes 1104 s)".
  std::string summary() const;
  const ContactParameters& contact() const { return contact_; }

 private:
  std::string result_key(const Treatment& treatment) const;
  struct State;
  DemModelOptions options_;
  Fidelity fidelity_;
  ContactParameters contact_;
  std::unique_ptr<State> state_;
};

}  // namespace draftlab::scenario

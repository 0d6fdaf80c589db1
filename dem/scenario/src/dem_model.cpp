#include "draftlab/scenario/dem_model.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "draftlab/core/error.hpp"
#include "draftlab/core/time.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/soil_bin.hpp"

namespace draftlab::scenario {

struct DemDraftModel::State {
  int expected = 0;
  int started = 0;
  int finished = 0;
  std::set<std::string> seen;
  DemModelStats stats;
  std::optional<dem::TriangleMesh> stl;
  std::string stl_hash;
  std::chrono::steady_clock::time_point study_start = std::chrono::steady_clock::now();
  bool any = false;
  double passes_done = 0;  // passes finished (whole ones), for the ETA
  int cached_first = 0;    // distinct treatments found in the cache
};

namespace {

std::string rakes_text(const std::set<double>& rakes) {
  std::ostringstream s;
  for (double r : rakes) s << (s.tellp() > 0 ? ", " : "") << key_number(r);
  return s.str();
}

std::string file_hash(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return fnv1a_hex(ss.str());
}

}  // namespace

DemDraftModel::DemDraftModel(DemModelOptions options)
    : options_(std::move(options)), fidelity_(fidelity_preset(options_.fidelity)), state_(std::make_unique<State>()) {
  if (options_.beds) {
    if (*options_.beds < 1 || *options_.beds > 100)
      throw InputError({.field = "--beds"}, "beds must be 1 to 100, got " + std::to_string(*options_.beds));
    fidelity_.beds = *options_.beds;
  }
  if (options_.steady_drift_fraction) {
    const double d = *options_.steady_drift_fraction;
    if (!(d > 0 && d <= 1))
      throw InputError({.field = "--steady-drift"}, "the steady drift allowance must be in (0, 1], got " + key_number(d));
    fidelity_.steady_drift_fraction = d;
  }
  if (options_.calibration) {
    const Calibration c = read_calibration(*options_.calibration);
    contact_ = c.contact;
    // A soil calibration (format 2) also sets the particles' density its bed was calibrated with.
    fidelity_.particle_density_kg_per_m3 = c.particle_density_kg_per_m3;
  }
  if (options_.layer) {
    const auto& l = *options_.layer;
    if (!(l.depth_cm > 0) || !(units::cm_to_m(l.depth_cm) < fidelity_.bed_height_m))
      throw InputError({.field = "layer depth_cm"}, "a layer at " + key_number(l.depth_cm) + " cm is not inside the " +
                                                        fidelity_.name + " bed");
    if (!(l.strength_ratio > 0) || !std::isfinite(l.strength_ratio))
      throw InputError({.field = "layer strength_ratio"}, "a layer's strength ratio must be > 0");
    fidelity_.layer_depth_m = units::cm_to_m(l.depth_cm);
    fidelity_.layer_surface_energy_ratio = l.strength_ratio;
  }
  if (options_.tool_adhesion_kPa) {
    if (!(*options_.tool_adhesion_kPa >= 0) || !std::isfinite(*options_.tool_adhesion_kPa))
      throw InputError({.field = "adhesion_kPa"}, "tool adhesion must be >= 0 kPa");
    if (!(contact_.static_friction > 0))
      throw InputError({.field = "adhesion_kPa"}, "tool adhesion is carried by friction: the soil's static friction is 0");
    fidelity_.tool_surface_energy_J_per_m2 =
        tool_surface_energy_for_adhesion_J_per_m2(*options_.tool_adhesion_kPa, fidelity_, contact_);
  }
  if (options_.tine_stl) {
    state_->stl = dem::read_stl(*options_.tine_stl);
    require_closed_tine_in_metres(state_->stl->vertices, state_->stl->triangles, options_.tine_stl->string());
    state_->stl_hash = file_hash(*options_.tine_stl);
  }
}

DemDraftModel::~DemDraftModel() = default;

void DemDraftModel::expect(int treatments) const { state_->expected = treatments; }

DemModelStats DemDraftModel::stats() const { return state_->stats; }

std::string DemDraftModel::summary() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - state_->study_start).count();
  std::ostringstream o;
  o << state_->finished << " treatments (" << fidelity_.beds << (fidelity_.beds == 1 ? " bed" : " beds")
    << " each): " << state_->stats.computed << " simulated, " << state_->stats.reused << " cached; done in "
    << duration_text(elapsed) << " (making beds " << duration_text(state_->stats.bed_wall_s) << ", passes "
    << duration_text(state_->stats.pass_wall_s) << ")";
  return o.str();
}

void DemDraftModel::check(const Treatment& t) const {
  if (!state_->stl && !options_.rakes_deg.count(t.rake_deg))
    throw InputError({.field = "rake_deg"}, "no tine with rake " + key_number(t.rake_deg) +
                                                " deg: the DEM's tines have rake " + rakes_text(options_.rakes_deg) +
                                                " deg (or give --tine-stl)");
  const double depth_m = units::cm_to_m(t.working_depth_cm());
  const double r = fidelity_.particle_radius_m * (fidelity_.size.kind == SizeKind::fixed ? fidelity_.size.scale
                                                                                          : fidelity_.size.max_scale);
  // The bed settles below its skim height; the bin's own check (run_tine) uses the real surface.
  const double max_depth_m = fidelity_.bed_height_m - 2 * r;
  if (!(depth_m > 0) || depth_m > max_depth_m)
    throw InputError({.field = "depth_cm"}, "depth " + key_number(t.working_depth_cm()) +
                                                " cm is beyond the bin: the " + fidelity_.name +
                                                " bed allows up to " + key_number(std::floor(units::m_to_cm(max_depth_m))) +
                                                " cm");
  if (!(t.speed_kph > 0)) throw InputError({.field = "speed_kph"}, "the tine needs a speed > 0");
  treatment_pass_plan(fidelity_, t, state_->stl);  // a bin too short for the tine, before any bed
}

int DemDraftModel::beds() const { return std::max(1, fidelity_.beds); }

void DemDraftModel::make_bed(int index) const {
  Fidelity fb = fidelity_;
  fb.bed_seed = index;
  const Bed bed = bed_from_cache(options_.cache_dir, fb, contact_, options_.threads, {});
  state_->stats.bed_wall_s += bed.info.wall_s;
}

bool DemDraftModel::cached(const Treatment& t) const {
  return PredictionCache(options_.cache_dir).find(result_key(t)).has_value();
}

std::filesystem::path DemDraftModel::cache_entry(const Treatment& t) const {
  return PredictionCache(options_.cache_dir).entry_path(result_key(t));
}

std::string DemDraftModel::result_key(const Treatment& t) const {
  return cache_key({{"speed_kph", key_number(t.speed_kph)},
                    {"rake_deg", key_number(t.rake_deg)},
                    {"working_depth_cm", key_number(t.working_depth_cm())},
                    {"width_cm", key_number(t.width_cm)},
                    {"surface_energy_J_per_m2", key_number(contact_.surface_energy_J_per_m2)},
                    {"restitution", key_number(contact_.restitution)},
                    {"static_friction", key_number(contact_.static_friction)},
                    {"rolling_friction", key_number(contact_.rolling_friction)},
                    {"fidelity", describe(fidelity_)},
                    {"tine_stl", state_->stl_hash},
                    {"scenario", kScenarioVersion},
                    {"engine", options_.engine_version},
                    {"model_source", model_source_id()}});
}

DraftPrediction DemDraftModel::predict(const Treatment& t, const Soil&) const {
  check(t);
  const std::string key = result_key(t);
  PredictionCache cache(options_.cache_dir);
  if (!state_->any) state_->study_start = std::chrono::steady_clock::now(), state_->any = true;
  const bool first_time = state_->seen.insert(key).second;
  if (first_time) ++state_->started;
  // (Built with a stream: GCC 12 -O3 warns falsely on literal + std::string chains, -Wrestrict.)
  std::ostringstream label_text;
  label_text << "[dem " << state_->started;
  if (state_->expected) label_text << "/" << state_->expected;
  label_text << "] " << key_number(t.speed_kph) << " km/h, rake " << key_number(t.rake_deg) << ", depth "
             << key_number(t.working_depth_cm()) << " cm";
  const std::string label = label_text.str();
  std::optional<std::map<std::string, double>> v = cache.find(key);
  if (v && options_.vtk_dir && first_time) {
    // Frames are asked for, and a cached result has none: simulate it again (same result), once
    // (the other blocks of the treatment share it).
    if (options_.notes)
      std::fprintf(options_.notes, "%s: cached, simulated again to write its --vtk frames\n", label.c_str());
    v.reset();
  }
  const int beds = std::max(1, fidelity_.beds);
  const auto unsteady = [&](std::size_t bed, double drift) {
    return UnsteadyDraft("DEM draft for " + describe(t) + " is not steady over its measuring stretch (bed " +
                         std::to_string(bed) + "): its last third differs from its first by " +
                         std::to_string(100 * drift) + " %, more than the " + fidelity_.name + " preset's " +
                         std::to_string(100 * fidelity_.steady_drift_fraction) + " %");
  };
  if (v) {
    ++state_->stats.reused;
    if (first_time) ++state_->cached_first;
    if (v->count("not_steady_bed")) {
      if (first_time) ++state_->finished;
      throw unsteady(static_cast<std::size_t>(v->at("not_steady_bed")), v->at("stretch_drift_fraction"));
    }
  } else {
    const auto t_treatment = std::chrono::steady_clock::now();
    int bed_index = 0;
    auto pass_start = std::chrono::steady_clock::now();
    std::string last_stage;
    auto stage_start = pass_start;
    Progress bar;
    if (options_.progress)
      bar = [&](const std::string& stage, double f) {
        const auto now = std::chrono::steady_clock::now();
        if (stage != last_stage) last_stage = stage, stage_start = now;
        DemProgress at;
        at.label = label;
        at.bed = bed_index + 1;
        at.beds = beds;
        at.stage = stage;
        at.fraction = f;
        at.elapsed_s = std::chrono::duration<double>(now - state_->study_start).count();
        // The study's remaining time from the passes made so far (the beds are made once, at its start).
        if (stage == "tine" && state_->expected > 0) {
          const double done = state_->passes_done + f;
          const double total = static_cast<double>(state_->expected - state_->cached_first) * beds;
          if (done > 0.05) {
            const double per_pass =
                (state_->stats.pass_wall_s + std::chrono::duration<double>(now - pass_start).count()) / done;
            at.remaining_s = per_pass * std::max(0.0, total - done);
          }
        } else if (f > 0.02) {
          at.stage_left_s = std::chrono::duration<double>(now - stage_start).count() * (1 - f) / f;
        }
        options_.progress(at);
      };
    std::vector<TineRun> runs;
    std::vector<BedInfo> infos;
    double bed_wall = 0, pass_wall = 0;
    for (bed_index = 0; bed_index < beds; ++bed_index) {
      Fidelity fb = fidelity_;
      fb.bed_seed = bed_index;
      Bed bed = bed_from_cache(options_.cache_dir, fb, contact_, options_.threads, bar);
      bed_wall += bed.info.wall_s;
      state_->stats.bed_wall_s += bed.info.wall_s;
      pass_start = std::chrono::steady_clock::now();
      TineRunOptions o;
      o.threads = options_.threads;
      o.progress = bar;
      o.stl_tine = state_->stl;
      o.steady.drift_fraction = fidelity_.steady_drift_fraction;
      if (options_.vtk_dir) {
        std::ostringstream folder;
        folder << "v" << key_number(t.speed_kph) << "_r" << key_number(t.rake_deg) << "_d"
               << key_number(t.working_depth_cm());
        if (beds > 1) folder << "_bed" << bed_index;
        o.vtk_dir = *options_.vtk_dir / folder.str();
      }
      runs.push_back(run_tine(bed, fidelity_, t, o));
      infos.push_back(bed.info);
      pass_wall += runs.back().wall_s;
      state_->stats.pass_wall_s += runs.back().wall_s;
      state_->passes_done += 1;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_treatment).count();
    if (options_.progress) {
      DemProgress finished;
      finished.label = label;
      finished.done = true;
      finished.bed = finished.beds = beds;
      finished.wall_s = wall;
      finished.bed_wall_s = bed_wall;
      finished.pass_wall_s = pass_wall;
      options_.progress(finished);
    }
    // The figure is the fixed stretch's mean; a stretch whose last third still differs from its
    // first by more than the preset's allowance is not a steady draft, and no number is made.
    double mean = 0, half_width_sq = 0, lo = 1e300, hi = -1e300, shank = 0, blade = 0, vertical = 0, lateral = 0,
           drift = 0, density = 0, particles = 0, check = 0, t_begin = 0, t_end = 0, pass_stability = 0,
           bed_stability = 0, min_step = 1e300;
    int found = 0;
    const double n = static_cast<double>(runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const MeasuredStretch& m = runs[i].stretch;
      if (m.samples < 20)
        throw std::runtime_error("DEM draft for " + describe(t) + ": its measuring stretch holds " +
                                 std::to_string(m.samples) + " force samples (at least 20 needed)");
      if (std::abs(m.drift_fraction) > fidelity_.steady_drift_fraction) {
        cache.store(key, {{"not_steady_bed", static_cast<double>(i)},
                          {"stretch_drift_fraction", m.drift_fraction},
                          {"wall_s", wall}});
        ++state_->stats.computed;
        if (first_time) ++state_->finished;
        throw unsteady(i, m.drift_fraction);
      }
      mean += m.mean_N / n;
      half_width_sq += std::pow((m.ci_high_N - m.ci_low_N) / 2, 2);
      lo = std::min(lo, m.mean_N);
      hi = std::max(hi, m.mean_N);
      for (std::size_t k = 0; k < runs[i].forces.part_names.size(); ++k) {
        if (runs[i].forces.part_names[k] == "shank") shank += m.part_mean_N[k] / n;
        if (runs[i].forces.part_names[k] == "blade") blade += m.part_mean_N[k] / n;
      }
      vertical += m.vertical_N / n;
      lateral += m.lateral_N / n;
      drift = std::max(drift, std::abs(m.drift_fraction));
      density += infos[i].bulk_density_kg_per_m3 / n;
      particles += static_cast<double>(infos[i].particles) / n;
      t_begin += m.t_begin_s / n;
      t_end += m.t_end_s / n;
      if (runs[i].steady.window) check += runs[i].steady.window->mean, ++found;
      pass_stability = std::max(pass_stability, runs[i].steps.max_stability_ratio);
      bed_stability = std::max(bed_stability, infos[i].steps.max_stability_ratio);
      min_step = std::min({min_step, runs[i].steps.min_step_s, infos[i].steps.min_step_s});
    }
    double sd = 0;
    for (const TineRun& one : runs) sd += runs.size() > 1 ? std::pow(one.stretch.mean_N - mean, 2) / (n - 1) : 0.0;
    sd = std::sqrt(sd);
    const double half_width = std::sqrt(half_width_sq) / n;  // of the mean of independent passes
    v = std::map<std::string, double>{{"draft_kN", units::N_to_kN(mean)},
                                      {"ci_low_kN", units::N_to_kN(mean - half_width)},
                                      {"ci_high_kN", units::N_to_kN(mean + half_width)},
                                      {"beds", n},
                                      {"bed_sd_kN", units::N_to_kN(sd)},
                                      {"bed_min_kN", units::N_to_kN(lo)},
                                      {"bed_max_kN", units::N_to_kN(hi)},
                                      {"blade_kN", units::N_to_kN(blade)},
                                      {"shank_kN", units::N_to_kN(shank)},
                                      {"stretch_drift_fraction", drift},
                                      {"measure_from_m", runs.front().stretch.from_m},
                                      {"measure_to_m", runs.front().stretch.to_m},
                                      {"steady_check_beds", found},
                                      {"steady_check_kN", found ? units::N_to_kN(check / found) : 0.0},
                                      {"window_begin_s", t_begin},
                                      {"window_end_s", t_end},
                                      {"vertical_kN", units::N_to_kN(vertical)},
                                      {"lateral_kN", units::N_to_kN(lateral)},
                                      {"bed_bulk_density_kg_per_m3", density},
                                      {"bed_particles", particles},
                                      {"pass_max_stability_ratio", pass_stability},
                                      {"bed_max_stability_ratio", bed_stability},
                                      {"min_time_step_s", min_step},
                                      {"wall_s", wall}};
    cache.store(key, *v);
    ++state_->stats.computed;
  }
  if (first_time) ++state_->finished;
  DraftPrediction p;
  p.draft_kN = v->at("draft_kN");
  p.draft_ci_low_kN = v->at("ci_low_kN");
  p.draft_ci_high_kN = v->at("ci_high_kN");
  for (const char* k : {"window_begin_s", "window_end_s", "vertical_kN", "lateral_kN", "bed_bulk_density_kg_per_m3",
                        "bed_particles", "beds", "bed_sd_kN", "bed_min_kN", "bed_max_kN", "blade_kN", "shank_kN",
                        "stretch_drift_fraction", "measure_from_m", "measure_to_m", "steady_check_beds",
                        "steady_check_kN", "pass_max_stability_ratio", "bed_max_stability_ratio",
                        "min_time_step_s"})
    p.details[k] = v->at(k);
  return p;
}

}  // namespace draftlab::scenario

#include "draftlab/scenario/dem_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "draftlab/core/error.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/soil_bin.hpp"

namespace draftlab::scenario {

struct DemDraftModel::State {
  int expected = 0;
  int started = 0;
  std::set<std::string> seen;
  DemModelStats stats;
  std::optional<dem::TriangleMesh> stl;
  std::string stl_hash;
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
  if (options_.calibration) {
    const Calibration c = read_calibration(*options_.calibration);
    contact_ = c.contact;
    // A soil calibration (format 2) also sets the particles' density its bed was calibrated with.
    fidelity_.particle_density_kg_per_m3 = c.particle_density_kg_per_m3;
  }
  if (options_.tine_stl) {
    state_->stl = dem::read_stl(*options_.tine_stl);
    state_->stl_hash = file_hash(*options_.tine_stl);
  }
}

DemDraftModel::~DemDraftModel() = default;

void DemDraftModel::expect(int treatments) const { state_->expected = treatments; }

DemModelStats DemDraftModel::stats() const { return state_->stats; }

DraftPrediction DemDraftModel::predict(const Treatment& t, const Soil&) const {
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

  const std::string key = cache_key({{"speed_kph", key_number(t.speed_kph)},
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
  PredictionCache cache(options_.cache_dir);
  if (state_->seen.insert(key).second) ++state_->started;
  // (Built with a stream: GCC 12 -O3 warns falsely on literal + std::string chains, -Wrestrict.)
  std::ostringstream label_text;
  label_text << "[dem " << state_->started;
  if (state_->expected) label_text << "/" << state_->expected;
  label_text << "] " << key_number(t.speed_kph) << " km/h, rake " << key_number(t.rake_deg) << ", depth "
             << key_number(t.working_depth_cm()) << " cm";
  const std::string label = label_text.str();
  std::optional<std::map<std::string, double>> v = cache.find(key);
  if (v) {
    ++state_->stats.reused;
    if (options_.progress) std::fprintf(options_.progress, "\r%s: cached\x1b[K\n", label.c_str());
  } else {
    Progress bar;
    if (options_.progress)
      bar = [&](const std::string& stage, double f) {
        const int w = 30, n = static_cast<int>(f * w);
        std::fprintf(options_.progress, "\r%s: %-6s [%s%s] %3d%%\x1b[K", label.c_str(), stage.c_str(),
                     std::string(static_cast<std::size_t>(n), '#').c_str(),
                     std::string(static_cast<std::size_t>(w - n), '.').c_str(), static_cast<int>(f * 100));
        std::fflush(options_.progress);
      };
    Bed bed = bed_from_cache(options_.cache_dir, fidelity_, contact_, options_.threads, bar);
    TineRunOptions o;
    o.threads = options_.threads;
    o.progress = bar;
    o.stl_tine = state_->stl;
    o.steady.drift_fraction = fidelity_.steady_drift_fraction;
    if (options_.vtk_dir) {
      std::ostringstream folder;
      folder << "v" << key_number(t.speed_kph) << "_r" << key_number(t.rake_deg) << "_d"
             << key_number(t.working_depth_cm());
      o.vtk_dir = *options_.vtk_dir / folder.str();
    }
    const TineRun run = run_tine(bed, fidelity_, t, o);
    if (options_.progress) std::fprintf(options_.progress, "\r%s: done in %.0f s\x1b[K\n", label.c_str(), run.wall_s);
    if (!run.steady.window)
      throw std::runtime_error("DEM draft for " + describe(t) + " reached no steady state: " + run.steady.reason);
    const SteadyWindow& w = *run.steady.window;
    v = std::map<std::string, double>{{"draft_kN", units::N_to_kN(w.mean)},
                                      {"ci_low_kN", units::N_to_kN(w.ci_low)},
                                      {"ci_high_kN", units::N_to_kN(w.ci_high)},
                                      {"window_begin_s", w.t_begin_s},
                                      {"window_end_s", w.t_end_s},
                                      {"vertical_kN", units::N_to_kN(run.mean_vertical_N)},
                                      {"lateral_kN", units::N_to_kN(run.mean_lateral_N)},
                                      {"bed_bulk_density_kg_per_m3", bed.info.bulk_density_kg_per_m3},
                                      {"bed_particles", static_cast<double>(bed.info.particles)},
                                      {"wall_s", run.wall_s}};
    cache.store(key, *v);
    ++state_->stats.computed;
  }
  DraftPrediction p;
  p.draft_kN = v->at("draft_kN");
  p.draft_ci_low_kN = v->at("ci_low_kN");
  p.draft_ci_high_kN = v->at("ci_high_kN");
  for (const char* k : {"window_begin_s", "window_end_s", "vertical_kN", "lateral_kN", "bed_bulk_density_kg_per_m3",
                        "bed_particles"})
    p.details[k] = v->at(k);
  return p;
}

}  // namespace draftlab::scenario

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "command.hpp"
#include "ranks.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/core/time.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/soil_lab_report.hpp"

namespace draftlab::app {

// Shared with `calibrate soil` (cmd_calibrate_soil.cpp).
std::vector<double> stress_list(const QCommandLineParser& p, const QString& option);
std::vector<double> stress_list(const QCommandLineParser& p, const QString& option) {
  std::vector<double> out;
  std::stringstream ss(to_std(p.value(option)));
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(item, &used);
      if (used == item.size() && std::isfinite(x) && x > 0) {
        out.push_back(x);
        continue;
      }
    } catch (const std::exception&) {
    }
    throw InputError({.field = "--" + to_std(option)}, "'" + item + "' is not a positive stress in kPa");
  }
  if (out.size() < 3) throw InputError({.field = "--" + to_std(option)}, "needs three or more stresses (kPa)");
  return out;
}

namespace {

using Values = std::map<std::string, double>;

std::string stress_label(scenario::StrengthTest test, double kPa) {
  return std::string(test == scenario::StrengthTest::shear ? "normal " : "sigma3 ") + scenario::key_number(kPa) + " kPa";
}

// A shear or triaxial test's stresses as jobs in a cache folder (--cache): the sample made once
// there (strength_sample_from_cache), each stress's figures an entry keyed by the sample's inputs
// and the stress, so that mpirun's ranks share the stresses and a rerun resumes.
class StrengthRuns : public CachedJobs {
 public:
  StrengthRuns(const scenario::LabSetup& setup, scenario::StrengthTest test, std::vector<double> stresses_kPa,
               const std::filesystem::path& dir)
      : CachedJobs(dir), setup_(setup), test_(test), stresses_(std::move(stresses_kPa)), dir_(dir) {}
  int count() const override { return static_cast<int>(stresses_.size()); }
  void prepare(int rank, int size) override {
    CachedJobs::prepare(rank, size);
    (void)sample();  // every rank needs it: the first to its lock makes it, the others read it
  }
  void run(int job) override {
    if (test_ == scenario::StrengthTest::shear) (void)curve(job);
    else (void)point(job);
  }
  std::string label(int job) const { return stress_label(test_, stress(job)); }
  int simulated() const { return simulated_; }  // by this process
  // Every stress from the folder, or simulated (and stored) when missing.
  scenario::ShearResult shear() const {
    std::vector<scenario::ShearCurve> curves;
    for (int j = 0; j < count(); ++j) curves.push_back(curve(j));
    return scenario::shear_result(setup_, sample(), std::move(curves));
  }
  scenario::TriaxialResult triaxial() const {
    std::vector<scenario::TriaxialPoint> points;
    for (int j = 0; j < count(); ++j) points.push_back(point(j));
    return scenario::triaxial_result(setup_, sample(), std::move(points));
  }

 private:
  double stress(int job) const { return stresses_.at(static_cast<std::size_t>(job)); }
  std::string key(int job) const override {
    auto parts = scenario::strength_sample_key_parts(setup_, test_);
    parts["kind"] = "lab-stress/1";
    parts["stress_kPa"] = scenario::key_number(stress(job));
    parts["engine"] = DRAFTLAB_VERSION;
    return scenario::cache_key(parts);
  }
  const scenario::LabSample& sample() const {
    if (!sample_) sample_ = scenario::strength_sample_from_cache(setup_, test_, dir_);
    return *sample_;
  }
  // A series's point i under NAME/i.
  static void put(Values& v, const std::string& name, const std::vector<double>& xs) {
    v[name + "/n"] = static_cast<double>(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) v[name + "/" + std::to_string(i)] = xs[i];
  }
  static std::vector<double> get(const Values& v, const std::string& name) {
    std::vector<double> xs(static_cast<std::size_t>(v.at(name + "/n")));
    for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = v.at(name + "/" + std::to_string(i));
    return xs;
  }
  scenario::ShearCurve curve(int job) const {
    if (const auto v = find(key(job))) {
      scenario::ShearCurve c;
      c.normal_stress_kPa = v->at("normal_stress_kPa");
      c.peak_shear_kPa = v->at("peak_shear_kPa");
      c.residual_shear_kPa = v->at("residual_shear_kPa");
      c.peak_displacement_mm = v->at("peak_displacement_mm");
      c.displacement_mm = get(*v, "displacement_mm");
      c.shear_kPa = get(*v, "shear_kPa");
      c.normal_kPa = get(*v, "normal_kPa");
      c.sphere_steps = static_cast<long>(v->at("sphere_steps"));
      return c;
    }
    const scenario::ShearCurve c = scenario::shear_at(setup_, sample(), stress(job));
    ++simulated_;
    Values v{{"normal_stress_kPa", c.normal_stress_kPa},
             {"peak_shear_kPa", c.peak_shear_kPa},
             {"residual_shear_kPa", c.residual_shear_kPa},
             {"peak_displacement_mm", c.peak_displacement_mm},
             {"sphere_steps", static_cast<double>(c.sphere_steps)}};
    put(v, "displacement_mm", c.displacement_mm);
    put(v, "shear_kPa", c.shear_kPa);
    put(v, "normal_kPa", c.normal_kPa);
    store(key(job), v);
    return c;
  }
  scenario::TriaxialPoint point(int job) const {
    if (const auto v = find(key(job)))
      return {v->at("confining_kPa"), v->at("peak_axial_kPa"), v->at("peak_deviator_kPa"),
              v->at("axial_strain_at_peak"), static_cast<long>(v->at("sphere_steps"))};
    const scenario::TriaxialPoint p = scenario::triaxial_at(setup_, sample(), stress(job));
    ++simulated_;
    store(key(job), {{"confining_kPa", p.confining_kPa},
                     {"peak_axial_kPa", p.peak_axial_kPa},
                     {"peak_deviator_kPa", p.peak_deviator_kPa},
                     {"axial_strain_at_peak", p.axial_strain_at_peak},
                     {"sphere_steps", static_cast<double>(p.sphere_steps)}});
    return p;
  }
  scenario::LabSetup setup_;
  scenario::StrengthTest test_;
  std::vector<double> stresses_;
  std::filesystem::path dir_;
  mutable std::optional<scenario::LabSample> sample_;
  mutable int simulated_ = 0;
};

// The repose test's heaps as jobs in a cache folder (--cache), each heap's figures an entry.
class ReposeHeaps : public CachedJobs {
 public:
  ReposeHeaps(const scenario::Fidelity& f, const scenario::ContactParameters& c, const scenario::ReposeOptions& o,
              const std::filesystem::path& dir)
      : CachedJobs(dir), fidelity_(f), contact_(c), options_(o) {}
  int count() const override { return fidelity_.repose_repeats; }
  void run(int job) override { (void)heap(job); }
  std::string label(int job) const {
    return "heap " + std::to_string(job + 1) + " (seed " + std::to_string(options_.seed + static_cast<std::uint64_t>(job)) + ")";
  }
  int simulated() const { return simulated_; }  // by this process
  scenario::ReposeResult result() const {
    std::vector<scenario::ReposeHeapRun> heaps;
    for (int k = 0; k < count(); ++k) heaps.push_back(heap(k));
    return scenario::repose_result(fidelity_, heaps);
  }

 private:
  std::string key(int job) const override {
    // A heap is the same in a set of any size: the key describes the preset with one heap.
    scenario::Fidelity one = fidelity_;
    one.repose_repeats = 1;
    return scenario::cache_key({{"kind", "repose-heap/1"},
                                {"fidelity", scenario::describe(one)},
                                {"seed", std::to_string(options_.seed + static_cast<std::uint64_t>(job))},
                                {"contact", scenario::contact_text(contact_)},
                                {"engine", DRAFTLAB_VERSION},
                                {"model_source", scenario::model_source_id()}});
  }
  scenario::ReposeHeapRun heap(int k) const {
    if (const auto v = find(key(k))) {
      scenario::ReposeHeapRun r;
      scenario::ReposeHeap& h = r.heap;
      h.seed = options_.seed + static_cast<std::uint64_t>(k);
      h.angle.mean_deg = v->at("heap_mean_deg");
      h.angle.spread_deg = v->at("heap_spread_deg");
      h.angle.height_m = v->at("heap_height_m");
      h.angle.apex_xy = {v->at("apex_x_m"), v->at("apex_y_m")};
      h.angle.fitted_azimuths = static_cast<int>(v->at("fitted_azimuths"));
      h.angle.per_azimuth_deg.resize(static_cast<std::size_t>(v->at("azimuths")));
      for (std::size_t i = 0; i < h.angle.per_azimuth_deg.size(); ++i)
        h.angle.per_azimuth_deg[i] = v->at("azimuth_deg/" + std::to_string(i));
      h.standing = v->at("standing") != 0;
      h.moving = v->at("moving") != 0;
      h.settle_after_lift_s = v->at("settle_after_lift_s");
      h.sink_m_per_s = v->at("sink_m_per_s");
      h.angle_deg = v->at("angle_deg");
      h.particles = static_cast<long>(v->at("particles"));
      h.carried = static_cast<long>(v->at("carried"));
      r.sphere_steps = static_cast<long>(v->at("sphere_steps"));
      r.simulated_s = v->at("simulated_s");
      return r;
    }
    const scenario::ReposeHeapRun r = scenario::run_repose_heap(fidelity_, contact_, options_, k);
    ++simulated_;
    const scenario::ReposeHeap& h = r.heap;
    Values v{{"heap_mean_deg", h.angle.mean_deg},
             {"heap_spread_deg", h.angle.spread_deg},
             {"heap_height_m", h.angle.height_m},
             {"apex_x_m", h.angle.apex_xy.x()},
             {"apex_y_m", h.angle.apex_xy.y()},
             {"fitted_azimuths", h.angle.fitted_azimuths},
             {"azimuths", static_cast<double>(h.angle.per_azimuth_deg.size())},
             {"standing", h.standing ? 1.0 : 0.0},
             {"moving", h.moving ? 1.0 : 0.0},
             {"settle_after_lift_s", h.settle_after_lift_s},
             {"sink_m_per_s", h.sink_m_per_s},
             {"angle_deg", h.angle_deg},
             {"particles", static_cast<double>(h.particles)},
             {"carried", static_cast<double>(h.carried)},
             {"sphere_steps", static_cast<double>(r.sphere_steps)},
             {"simulated_s", r.simulated_s}};
    for (std::size_t i = 0; i < h.angle.per_azimuth_deg.size(); ++i)
      v["azimuth_deg/" + std::to_string(i)] = h.angle.per_azimuth_deg[i];
    store(key(k), v);
    return r;
  }
  scenario::Fidelity fidelity_;
  scenario::ContactParameters contact_;
  scenario::ReposeOptions options_;
  mutable int simulated_ = 0;
};

// The ranks' share of a test's jobs (a team of one shares nothing). run() is false on a rank
// other than 0, whose part is then done (its results are in the cache); report(), after rank 0's
// pass, says what was simulated and what came from the cache, and where each rank's time went.
template <class Runs>
class LabShare {
 public:
  // prepare_phase: what Jobs::prepare does, when it simulates (the strength tests' sample).
  LabShare(Runs& runs, const char* noun, const char* prepare_phase = nullptr)
      : runs_(runs), noun_(noun), prepare_phase_(prepare_phase) {}
  bool run() {
    if (team().size() == 1) return true;
    result_ = share_jobs(runs_, "soiltest", [&](int j) { return runs_.label(j); });
    before_pass_ = runs_.simulated();
    return team().root();
  }
  void report() const {
    if (team().size() == 1) return;
    // Rank 0's own pass simulated whatever a dead rank left; the rest came from the cache.
    int simulated = runs_.simulated() - before_pass_;
    double wall = 0;
    for (const auto& r : result_.ranks) simulated += static_cast<int>(r.jobs_run.size()), wall = std::max(wall, r.wall_s);
    std::fprintf(stderr, "[soiltest] %d %s on %d ranks: %d simulated, %d cached; done in %s\n", runs_.count(), noun_,
                 team().size(), simulated, runs_.count() - simulated, duration_text(wall).c_str());
    print_rank_reports(stderr, "soiltest", result_, prepare_phase_);
  }

 private:
  Runs& runs_;
  const char* noun_;
  const char* prepare_phase_;
  dist::ShareResult result_;
  int before_pass_ = 0;
};

scenario::Calibration default_calibration() {
  // The thesis's Table 5.10 contact set on the preset's bed: what `predict --model dem` uses
  // without a calibration file.
  scenario::Calibration c;
  c.fidelity = "fast";
  return c;
}

}  // namespace

int cmd_soiltest(const QStringList& args) {
  QCommandLineParser p;
  p.addPositionalArgument("test", "density, shear, triaxial, cone or repose");
  p.addOption({"calibration", "calibration file (calibrate soil or calibrate repose; default thesis Table 5.10, "
                              "rained-in bed, particle density 1818 kg/m3)", "file"});
  p.addOption({"fidelity", "check, fast or thesis (default: the calibration's)", "name"});
  p.addOption({"json", "write the figures as JSON here", "file"});
  p.addOption({"lab-size", "standard or small (default: the calibration's)", "name"});
  p.addOption({"preparation", "override the bed's: none, density:KG_PER_M3 or stress:KPA", "text"});
  p.addOption({"particle-density", "override the particles' density (kg/m3)", "kg_per_m3"});
  p.addOption({"particle-diameter-mm", "spheres of this diameter instead of the preset's, the calibration carried "
                                       "to them keeping the bulk stresses (stiffness ~ d, adhesion ~ d^2): the "
                                       "calibration checked at another particle size; not for repose", "mm"});
  p.addOption({"particle-scaling", "with --particle-diameter-mm: stress (the default: stiffness ~ d, adhesion ~ "
                                   "d^2, Thakur et al. 2016) or bond (the presets' rule: surface energy ~ d^2 from "
                                   "4 mm, the granular Bond number kept)", "rule", "stress"});
  p.addOption({"normal-stresses", "shear: normal stresses in kPa (default: the calibration's, 10,20,40)", "list"});
  p.addOption({"confining", "triaxial: confining pressures in kPa (default: the calibration's, 10,20,40)", "list"});
  p.addOption({"cone-diameter-mm", "cone: base diameter (default: scaled with the particles, 2 diameters)", "mm"});
  p.addOption({"asae-cone", "cone: the ASAE S313 12.83 mm cone the thesis used"});
  p.addOption({"container-width-mm", "cone: container width (default 10 cone diameters)", "mm"});
  p.addOption({"shear-speed", "shear: the ring's speed (default 0.05 m/s)", "m_per_s"});
  p.addOption({"triaxial-speed", "triaxial: the platen's speed (default 0.05 m/s)", "m_per_s"});
  p.addOption({"seed", "the samples' factory seed (default: the calibration's)", "n"});
  p.addOption({"repeats", "repose: heaps from consecutive seeds (default: the preset's; check 1, fast 4)", "n"});
  p.addOption({"threads", "OpenMP threads (0: the default)", "n", "0"});
  p.addOption({"cache",
               "shear, triaxial, repose: keep the sample and each stress's (heap's) figures in this folder, so that a "
               "rerun resumes and the ranks of mpirun share the stresses (heaps); needed with several ranks",
               "dir"});
  QString test;
  int status = 0;
  if (!parse_named_or_exit(p, args,
                     "Virtual soil-lab tests on the DEM soil, on samples of the same particles and preparation as "
                     "the tillage bin: bulk density, direct shear (c, phi), triaxial (cubical, c, phi), cone index "
                     "(ASAE S313 shape) and angle of repose. Prints the figures and writes them as JSON.",
                     test, status))
    return status;
  return guarded("soiltest", [&] {
    const std::string name = to_std(test);
    if (name != "density" && name != "shear" && name != "triaxial" && name != "cone" && name != "repose")
      throw InputError({.field = "test"}, "unknown test '" + name + "' (known: density, shear, triaxial, cone, repose)");
    const std::clock_t cpu0 = std::clock();
    const auto wall0 = std::chrono::steady_clock::now();
    const std::string cal_file = p.isSet("calibration") ? to_std(p.value("calibration")) : "";
    scenario::Calibration cal = cal_file.empty() ? default_calibration() : scenario::read_calibration(cal_file);
    if (p.isSet("lab-size")) cal.lab_size = to_std(p.value("lab-size"));
    if (p.isSet("preparation")) cal.bed_preparation = to_std(p.value("preparation"));
    if (p.isSet("particle-density")) {
      const double rho = number_value(p, "particle-density");
      if (!(rho > 0 && rho < 20000)) throw InputError({.field = "--particle-density"}, "must lie in (0, 20000) kg/m3");
      cal.particle_density_kg_per_m3 = rho;
    }
    if (p.isSet("normal-stresses")) cal.normal_stresses_kPa = stress_list(p, "normal-stresses");
    if (p.isSet("confining")) cal.confining_kPa = stress_list(p, "confining");
    if (p.isSet("seed")) {
      const double s = number_value(p, "seed");
      if (!(s >= 0 && s == std::floor(s) && s < 1e15)) throw InputError({.field = "--seed"}, "must be a whole number >= 0");
      cal.lab_seed = static_cast<long>(s);
    }
    const std::optional<std::string> fidelity =
        p.isSet("fidelity") ? std::optional<std::string>(to_std(p.value("fidelity"))) : std::nullopt;
    scenario::LabSetup setup = scenario::lab_setup_from(cal, fidelity);
    setup.threads = static_cast<int>(number_value(p, "threads"));
    if (p.isSet("repeats")) {
      const double n = number_value(p, "repeats");
      if (!(n >= 1 && n <= 1000 && n == std::floor(n))) throw InputError({.field = "--repeats"}, "must be a whole number in [1, 1000]");
      setup.fidelity.repose_repeats = static_cast<int>(n);
    }
    if (p.isSet("particle-diameter-mm")) {
      const double d_mm = number_value(p, "particle-diameter-mm");
      if (!(d_mm > 0.5 && d_mm < 100)) throw InputError({.field = "--particle-diameter-mm"}, "must lie in (0.5, 100) mm");
      if (setup.fidelity.spheres_per_particle != 1)
        throw InputError({.field = "--particle-diameter-mm"}, "needs single-sphere particles (the " + setup.fidelity.name +
                                                             " preset's are clumps)");
      if (name == "repose") throw InputError({.field = "--particle-diameter-mm"}, "the repose heap has its own particles");
      const std::string rule = to_std(p.value("particle-scaling"));
      if (rule != "stress" && rule != "bond") throw InputError({.field = "--particle-scaling"}, "'" + rule + "' is not stress or bond");
      if (rule == "stress") setup.fidelity.scaled_from_radius_m = setup.fidelity.particle_radius_m;
      setup.fidelity.particle_radius_m = d_mm / 2000;
    }
    else if (p.isSet("particle-scaling")) {
      throw InputError({.field = "--particle-scaling"}, "needs --particle-diameter-mm");
    }
    if (p.isSet("asae-cone")) setup.geometry.cone_diameter_d = 0;
    if (p.isSet("triaxial-speed")) {
      const double v = number_value(p, "triaxial-speed");
      if (!(v > 0 && v < 10)) throw InputError({.field = "--triaxial-speed"}, "must lie in (0, 10) m/s");
      setup.geometry.triaxial_speed_m_per_s = v;
    }
    if (p.isSet("shear-speed")) {
      const double v = number_value(p, "shear-speed");
      if (!(v > 0 && v < 10)) throw InputError({.field = "--shear-speed"}, "must lie in (0, 10) m/s");
      setup.geometry.shear_speed_m_per_s = v;
    }
    if (p.isSet("cone-diameter-mm")) {
      const double mm = number_value(p, "cone-diameter-mm");
      if (!(mm > 0)) throw InputError({.field = "--cone-diameter-mm"}, "must be positive");
      setup.geometry.cone_diameter_override_m = mm / 1000;
    }
    if (p.isSet("container-width-mm")) {
      const double mm = number_value(p, "container-width-mm");
      if (!(mm > 0)) throw InputError({.field = "--container-width-mm"}, "must be positive");
      setup.geometry.cone_container_override_m = mm / 1000;
    }
    if (name == "cone") {
      const double D = scenario::cone_diameter_m(setup), W = scenario::cone_container_width_m(setup);
      if (D >= W)
        throw InputError({.field = p.isSet("container-width-mm") ? "--container-width-mm" : "--cone-diameter-mm"},
                         "the cone (" + scenario::key_number(D * 1000) + " mm) is larger than the container (" +
                             scenario::key_number(W * 1000) + " mm wide)");
    }

    const bool shares = name == "shear" || name == "triaxial" || name == "repose";
    if (team().size() > 1 && shares && !p.isSet("cache"))
      throw InputError({.field = "--cache"}, "several ranks share the " + name + " test's " +
                                                 (name == "repose" ? "heaps" : "stresses") +
                                                 " through --cache DIR (a folder every rank sees)");
    // One simulation (density, cone): rank 0's alone.
    if (!shares && !team().root()) return 0;
    std::optional<std::filesystem::path> cache_dir;
    if (p.isSet("cache")) cache_dir = to_std(p.value("cache"));
    const auto strength = [&](scenario::StrengthTest t, const std::vector<double>& stresses) {
      scenario::check_strength_stresses(t, stresses);
      return StrengthRuns(setup, t, stresses, *cache_dir);
    };

    JsonWriter j;
    j.begin_object()
        .field("test", name)
        .field("calibration", cal_file.empty() ? "none (thesis Table 5.10 contact set)" : cal_file)
        .field("fidelity", setup.fidelity.name)
        .field("lab_size", setup.geometry.name)
        .field("preparation", scenario::to_string(setup.preparation))
        .field("particle_density_kg_per_m3", setup.fidelity.particle_density_kg_per_m3)
        .field("particle_diameter_m", 2 * setup.fidelity.particle_radius_m)
        .field("surface_energy_J_per_m2", setup.contact.surface_energy_J_per_m2)
        .field("restitution", setup.contact.restitution)
        .field("static_friction", setup.contact.static_friction)
        .field("rolling_friction", setup.contact.rolling_friction)
        .field("seed", static_cast<long>(setup.seed));
    std::string summary;
    char buf[512];
    if (name == "density") {
      const auto r = scenario::run_density_test(setup);
      scenario::add_density(j, r);
      std::snprintf(buf, sizeof buf,
                    "bulk density %.1f kg/m3 in the core (solid fraction %.4f; whole mould %.1f kg/m3), pre-consolidation %.2f kPa, "
                    "%ld particles in a %.3f m mould",
                    r.sample.bulk_density_kg_per_m3, r.sample.solid_fraction, r.sample.mould_bulk_density_kg_per_m3,
                    r.sample.preconsolidation_kPa, r.sample.particles, r.container_side_m);
      summary = buf;
    } else if (name == "shear") {
      scenario::ShearResult r;
      if (cache_dir) {
        auto runs = strength(scenario::StrengthTest::shear, cal.normal_stresses_kPa);
        LabShare share(runs, "normal stresses", "sample phase");
        if (!share.run()) return 0;
        r = runs.shear();
        share.report();
      } else {
        r = scenario::run_shear_test(setup, cal.normal_stresses_kPa);
      }
      scenario::add_shear(j, r);
      for (const auto& c : r.curves) {
        std::snprintf(buf, sizeof buf, "normal %.2f kPa: peak %.3f kPa at %.1f mm, residual %.3f kPa\n",
                      c.normal_stress_kPa, c.peak_shear_kPa, c.peak_displacement_mm, c.residual_shear_kPa);
        summary += buf;
      }
      std::snprintf(buf, sizeof buf,
                    "peak: cohesion %.3f kPa (se %.3f), friction angle %.2f deg (se %.2f); residual: %.3f kPa, %.2f "
                    "deg; sample %.1f kg/m3",
                    r.peak.cohesion_kPa, r.peak.cohesion_se_kPa, r.peak.friction_angle_deg,
                    r.peak.friction_angle_se_deg, r.residual.cohesion_kPa, r.residual.friction_angle_deg,
                    r.sample.bulk_density_kg_per_m3);
      summary += buf;
    } else if (name == "triaxial") {
      scenario::TriaxialResult r;
      if (cache_dir) {
        auto runs = strength(scenario::StrengthTest::triaxial, cal.confining_kPa);
        LabShare share(runs, "confining pressures", "sample phase");
        if (!share.run()) return 0;
        r = runs.triaxial();
        share.report();
      } else {
        r = scenario::run_triaxial_test(setup, cal.confining_kPa);
      }
      scenario::add_triaxial(j, r);
      for (const auto& pt : r.points) {
        std::snprintf(buf, sizeof buf, "sigma3 %.2f kPa: peak sigma1 %.2f kPa (deviator %.2f) at axial strain %.3f\n",
                      pt.confining_kPa, pt.peak_axial_kPa, pt.peak_deviator_kPa, pt.axial_strain_at_peak);
        summary += buf;
      }
      std::snprintf(buf, sizeof buf,
                    "cohesion %.3f kPa (se %.3f), friction angle %.2f deg (se %.2f) (cubical triaxial); sample %.1f "
                    "kg/m3",
                    r.fit.cohesion_kPa, r.fit.cohesion_se_kPa, r.fit.friction_angle_deg, r.fit.friction_angle_se_deg,
                    r.sample.bulk_density_kg_per_m3);
      summary += buf;
    } else if (name == "cone") {
      const auto r = scenario::run_cone_test(setup);
      scenario::add_cone(j, r);
      for (std::size_t i = 0; i < r.depth_mm.size(); ++i) {
        std::snprintf(buf, sizeof buf, "base depth %7.1f mm: %9.2f kPa\n", r.depth_mm[i], r.cone_index_kPa[i]);
        summary += buf;
      }
      std::snprintf(buf, sizeof buf,
                    "cone index %.2f kPa (se %.2f; cone %.2f mm %s, container %.3f m, bed %.3f m at %.1f kg/m3)",
                    r.cone_index_mean_kPa, r.cone_index_se_kPa, r.cone_diameter_m * 1000,
                    r.scaled_with_particles ? "scaled with the particles" : "as given", r.container_width_m,
                    r.bed_depth_m, r.sample.bulk_density_kg_per_m3);
      summary += buf;
    } else {
      scenario::ReposeOptions o;
      o.seed = setup.seed;
      o.threads = setup.threads;
      scenario::ReposeResult r;
      if (cache_dir) {
        ReposeHeaps heaps(setup.fidelity, setup.contact, o, *cache_dir);
        LabShare share(heaps, "heaps");
        if (!share.run()) return 0;
        r = heaps.result();
        share.report();
      } else {
        r = scenario::run_repose(setup.fidelity, setup.contact, o);
      }
      scenario::add_repose(j, r);
      std::snprintf(buf, sizeof buf, "angle of repose %.2f deg (se %.2f over %zu heaps)%s", r.mean_deg,
                    r.standard_error_deg, r.heaps.size(), r.standing ? ", a heap stood as a column" : "");
      summary = buf;
    }
    const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    j.field("cpu_s", cpu_s).field("wall_s", wall_s).end_object();
    std::printf("soiltest %s (%s, %s lab): %s\ncost: %.1f s CPU, %.1f s wall\n", name.c_str(), setup.fidelity.name.c_str(),
                setup.geometry.name.c_str(), summary.c_str(), cpu_s, wall_s);
    if (p.isSet("json")) write_file_replacing(to_std(p.value("json")), j.str() + "\n");
    return 0;
  });
}

}  // namespace draftlab::app

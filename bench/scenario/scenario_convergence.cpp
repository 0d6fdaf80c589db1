// scenario_convergence KEY=VALUE...
//
// One point of the convergence study (issue 7): the `fast` preset with the particle radius, bin
// length and bin width changed, one bed made (fill, settle, skim, relax) and a tine drawn
// through a fresh copy of it for each depth asked for. Appends one row per depth to `out`, and
// the draft series of every pass to `series` when given, so the steady-state window can be
// checked by eye. Nothing is extrapolated: every figure is this run's.
//
//   scenario_convergence out=results/convergence.csv radius_mm=12.5 length_m=0.4 width_m=0.2
//     speed_kph=3 rake_deg=45 depths_cm=25,40 threads=1 [series=FILE] [label=TEXT]
//
// Keys (defaults: the fast preset and the treatment above): preset (check, fast or thesis), step_fraction (of
// the Rayleigh step, the longest step of the bed and the pass), stable_fraction (of the contacts' stable
// step, keep_step_stable; 1e9: the step never shortened), radius_mm,
// length_m, width_m, height_m (bin), bed_height_m, speed_kph, rake_deg, depths_cm, threads,
// settle_s, relax_s, and the fill's fill_rate_per_s (0: all at once), fill_velocity_m_per_s,
// fill_solid_fraction, with the engine's overlap_limit, and the contact parameters
// surface_energy_J_per_m2, restitution, static_friction, rolling_friction (default thesis Table 5.10),
// and the same four with a pass_ prefix to change them for the tine's pass only (the bed is made
// with the others), to tell the bed's part from the pass's; pass_jkr_dashpot=overlap takes the
// pass's JKR dashpots from the overlap (dem::Interaction::jkr_dashpot_from_overlap).
// The pass is the preset's (pass_plan: at `fast` the whole tool in the soil inside the bin at the
// start, stopping 12 cm + half a depth short of the far wall), so a longer bin gives a longer pass;
// the stretch_ columns are the preset's fixed measuring stretch, bed_seed picks another bed.
//
// cache=DIR keeps the bed (as predict's cache does: made once, under its lock) and each pass's
// rows in DIR, so that a rerun of the point resumes and the ranks of `mpirun -np N` share its
// depths (dist::share: depth i is rank i mod N's first); rank 0 appends every depth's rows in
// order, as one rank would. Several ranks need it. With it, bed_wall_s and bed_cpu_s are the
// passing rank's own time to get the bed (made, or waited for and read back).
//
// pass_stable_fractions=A,B,... draws the tine once per fraction through a fresh copy of the one bed,
// each pass under keep_step_stable at that fraction of the contacts' stable step (the bed keeps
// stable_fraction), and pass_steps_s=S,T,... once per FIXED step (never changed in the pass): the
// bed's and the pass's part of the time step told apart (issue 20). Each such row's label gets
// "-pass" and the fraction or "-fixed" and the step appended.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "draftlab/core/file.hpp"
#include "draftlab/core/treatment.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/soil_bin.hpp"
#include "draftlab/dist/share.hpp"
#include "draftlab/dist/team.hpp"
#include "key_value_args.hpp"

using namespace draftlab;
using namespace draftlab::scenario;
using draftlab::bench::list;
using draftlab::bench::number;
using draftlab::bench::parse_args;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Mean draft over the second half of the pass: a diagnostic beside the steady window (it is not
// a steady-state estimate and is labelled so in the output).
double second_half_mean(const ForceSeries& f) {
  const std::size_t n = f.draft_N.size();
  if (n < 2) return NAN;
  double s = 0;
  for (std::size_t i = n / 2; i < n; ++i) s += f.draft_N[i];
  return s / static_cast<double>(n - n / 2);
}

void write_header_if_new(const std::filesystem::path& p, const char* header) {
  if (std::filesystem::exists(p) && std::filesystem::file_size(p) > 0) return;
  std::ofstream(p) << header << "\n";
}

// One pass's output: its row of `out`, its lines of `series` and its log lines.
struct PassText {
  std::string row, series, note;
};

// A pass's entry in cache=DIR: the row, then the series and the notes, each after its marker line.
std::string entry_text(const PassText& t) { return t.row + "--series\n" + t.series + "--note\n" + t.note; }
PassText entry_from(const std::string& text) {
  const auto a = text.find("--series\n"), b = text.find("--note\n");
  if (a == std::string::npos || b == std::string::npos || b < a) throw std::runtime_error("malformed pass entry");
  return {text.substr(0, a), text.substr(a + 9, b - a - 9), text.substr(b + 7)};
}

// The point's depths as jobs for the ranks: a job is stored when its entry is in the folder.
class Passes : public dist::Jobs {
 public:
  Passes(int count, std::function<std::filesystem::path(int)> entry, std::function<void()> bed,
         std::function<PassText(int)> pass)
      : count_(count), entry_(std::move(entry)), bed_(std::move(bed)), pass_(std::move(pass)) {}
  int count() const override { return count_; }
  bool stored(int job) const override { return std::filesystem::exists(entry_(job)); }
  std::filesystem::path lock_file(int job) const override {
    auto p = entry_(job);
    p += ".lock";
    return p;
  }
  void run(int job) override { write_file_replacing(entry_(job), entry_text(pass_(job))); }
  void prepare(int, int) override { bed_(); }  // every rank: the first to the bed's lock makes it

 private:
  int count_;
  std::function<std::filesystem::path(int)> entry_;
  std::function<void()> bed_;
  std::function<PassText(int)> pass_;
};

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto a = parse_args(argc, argv);
    draftlab::bench::require_known(
        a, {"out", "series", "label", "preset", "radius_mm", "length_m", "width_m", "height_m", "bed_height_m",
            "speed_kph", "rake_deg", "depths_cm", "threads", "settle_s", "relax_s", "fill_rate_per_s",
            "fill_velocity_m_per_s", "fill_solid_fraction", "overlap_limit", "surface_energy_J_per_m2",
            "restitution", "static_friction", "rolling_friction", "pass_surface_energy_J_per_m2",
            "pass_restitution", "pass_static_friction", "pass_rolling_friction", "pass_jkr_dashpot", "bed_seed", "half",
            "frictionless_walls", "step_fraction", "stable_fraction", "cache", "pass_stable_fractions",
            "pass_steps_s"});
    if (!a.count("out")) throw std::invalid_argument("out=FILE is required");
    Fidelity f = fidelity_preset(a.count("preset") ? a.at("preset") : "fast");
    f.particle_radius_m = number(a, "radius_mm", f.particle_radius_m * 1000) / 1000;
    f.bin_length_m = number(a, "length_m", f.bin_length_m);
    f.bin_width_m = number(a, "width_m", f.bin_width_m);
    f.bin_height_m = number(a, "height_m", f.bin_height_m);
    f.bed_height_m = number(a, "bed_height_m", f.bed_height_m);
    f.settle_time_s = number(a, "settle_s", f.settle_time_s);
    f.relax_time_s = number(a, "relax_s", f.relax_time_s);
    // The thesis's fill (Tables 5.7, 5.8) at this preset's particles: a plate at a rate, shot down.
    f.fill_rate_per_s = number(a, "fill_rate_per_s", f.fill_rate_per_s);
    f.fill_velocity_m_per_s = number(a, "fill_velocity_m_per_s", f.fill_velocity_m_per_s);
    f.fill_solid_fraction = number(a, "fill_solid_fraction", f.fill_solid_fraction);
    f.overlap_limit = number(a, "overlap_limit", f.overlap_limit);
    f.bed_seed = static_cast<int>(number(a, "bed_seed", f.bed_seed));
    f.symmetric_half = number(a, "half", f.symmetric_half) != 0;
    f.frictionless_walls = number(a, "frictionless_walls", f.frictionless_walls) != 0;
    f.time_step_fraction = number(a, "step_fraction", f.time_step_fraction);  // of the Rayleigh step, bed and pass
    f.stable_step_fraction = number(a, "stable_fraction", f.stable_step_fraction);  // of the contacts' stable step
    f.name = f.name + "-variant";
    const int threads = static_cast<int>(number(a, "threads", 1));
    Treatment t;
    t.speed_kph = number(a, "speed_kph", 3);
    t.rake_deg = number(a, "rake_deg", 45);
    const std::vector<double> depths = list<double>(a.count("depths_cm") ? a.at("depths_cm") : "25");
    const std::string label = a.count("label") ? a.at("label") : "";

    // The whole variant (every field of the preset), hashed: rows made from a changed `fast`
    // preset are told apart from older ones.
    ContactParameters contact;  // thesis Table 5.10 (the library's default)
    contact.surface_energy_J_per_m2 = number(a, "surface_energy_J_per_m2", contact.surface_energy_J_per_m2);
    contact.restitution = number(a, "restitution", contact.restitution);
    contact.static_friction = number(a, "static_friction", contact.static_friction);
    contact.rolling_friction = number(a, "rolling_friction", contact.rolling_friction);
    ContactParameters pass_contact = contact;
    pass_contact.surface_energy_J_per_m2 =
        number(a, "pass_surface_energy_J_per_m2", contact.surface_energy_J_per_m2);
    pass_contact.restitution = number(a, "pass_restitution", contact.restitution);
    pass_contact.static_friction = number(a, "pass_static_friction", contact.static_friction);
    pass_contact.rolling_friction = number(a, "pass_rolling_friction", contact.rolling_friction);
    const bool dashpot_from_overlap = a.count("pass_jkr_dashpot") && a.at("pass_jkr_dashpot") == "overlap";
    if (a.count("pass_jkr_dashpot") && !dashpot_from_overlap)
      throw std::invalid_argument("pass_jkr_dashpot: only 'overlap' is known");
    const bool pass_differs = a.count("pass_surface_energy_J_per_m2") || a.count("pass_restitution") ||
                              a.count("pass_static_friction") || a.count("pass_rolling_friction") ||
                              dashpot_from_overlap;
    // The contact sets join the hash only when changed, so the rows of Table 5.10 keep their hashes.
    std::string variant = describe(f);
    if (a.count("surface_energy_J_per_m2") || a.count("restitution") || a.count("static_friction") ||
        a.count("rolling_friction"))
      variant += contact_text(contact) + ";";
    if (pass_differs)
      variant += "pass:" + contact_text(pass_contact) + ";" + (dashpot_from_overlap ? "jkr_dashpot=overlap;" : "");
    const std::string preset_hash = fnv1a_hex(variant);
    std::fprintf(stderr, "variant %s: %s\n", preset_hash.c_str(), variant.c_str());
    dist::Team& team = dist::world();
    std::optional<std::filesystem::path> cache;
    if (a.count("cache")) cache = a.at("cache");
    if (team.size() > 1 && !cache) throw std::invalid_argument("several ranks share the depths through cache=DIR");
    const auto ckpt = std::filesystem::temp_directory_path() /
                      ("scenario_convergence_" + std::to_string(::getpid()) + ".dlckpt");
    std::optional<Bed> bed;
    double bed_wall = 0, bed_cpu = 0;
    const auto get_bed = [&] {
      if (bed) return;
      const double cpu0 = cpu_seconds();
      const auto w0 = std::chrono::steady_clock::now();
      bed = cache ? bed_from_cache(*cache, f, contact, threads) : make_bed(f, contact, threads);
      bed_wall = since(w0), bed_cpu = cpu_seconds() - cpu0;
      const BedInfo& info = bed->info;
      std::fprintf(stderr,
                   "bed: %ld particles, surface %.4f m, %.0f kg/m3, %.1f s wall, %.1f s CPU; %ld steps, shortest %.3g s "
                   "(preset %.3g s), step / stable step up to %.2f\n",
                   info.particles, info.surface_z_m, info.bulk_density_kg_per_m3, bed_wall, bed_cpu, info.steps.steps,
                   info.steps.min_step_s, bed_time_step_s(f), info.steps.max_stability_ratio);
      bed->system.write_checkpoint(ckpt);
    };

    const std::filesystem::path out = a.at("out");
    // The passes: the bed's own rule, or one per pass fraction and per fixed step.
    struct PassRule {
      Fidelity f;
      std::string suffix;
      bool fixed_step = false;  // the pass starts at f's bed step and keeps it
    };
    std::vector<PassRule> rules;
    for (double fr : list<double>(a.count("pass_stable_fractions") ? a.at("pass_stable_fractions") : "")) {
      Fidelity g = f;
      g.stable_step_fraction = fr;
      char text[32];
      std::snprintf(text, sizeof text, "-pass%g", fr);
      rules.push_back({g, text});
    }
    for (double step : list<double>(a.count("pass_steps_s") ? a.at("pass_steps_s") : "")) {
      // The preset's step set to `step` and never shortened (keep_step_stable holds it there).
      Fidelity g = f;
      g.time_step_fraction = f.time_step_fraction * step / bed_time_step_s(f);
      g.stable_step_fraction = 1e9;
      char text[32];
      std::snprintf(text, sizeof text, "-fixed%.3g", step);
      rules.push_back({g, text, true});
    }
    if (rules.empty()) rules.push_back({f, ""});
    const auto pass = [&](double d, const PassRule& rule) {
      const Fidelity& pf = rule.f;
      get_bed();
      const BedInfo& info = bed->info;
      const double dt = bed->system.time_step_s();
      t.depth_cm = d;
      Bed run_bed{dem::System::read_checkpoint(ckpt), info, bed->soil, bed->steel};
      run_bed.system.set_threads(threads);
      if (pass_differs) {
        // As make_soil_system pairs them: soil on soil and soil on steel alike.
        dem::Interaction in = soil_interaction(pass_contact, f, f.particle_radius_m);
        in.jkr_dashpot_from_overlap = dashpot_from_overlap;
        run_bed.system.set_interaction(run_bed.soil, run_bed.soil, in);
        run_bed.system.set_interaction(run_bed.soil, run_bed.steel, in);
      }
      const double c0 = cpu_seconds();
      std::string reason;
      TineRun run;
      try {
        TineRunOptions o;
        o.threads = threads;
        if (rule.fixed_step) run_bed.system.set_time_step(bed_time_step_s(pf));
        run = run_tine(run_bed, pf, t, o);
        if (!run.steady.window) reason = run.steady.reason;
      } catch (const std::exception& e) {
        reason = std::string("aborted: ") + e.what();
      }
      const double tine_cpu = cpu_seconds() - c0;
      const double pass_m = treatment_pass_plan(f, t, std::nullopt).travel_m;
      for (char& c : reason)
        if (c == ',' || c == '\n') c = ';';
      std::ostringstream o;
      o.precision(6);
      o << label + rule.suffix << "," << f.particle_radius_m * 1000 << "," << f.bin_length_m << "," << f.bin_width_m << ","
        << f.bed_height_m << "," << t.speed_kph << "," << t.rake_deg << "," << d << "," << info.particles << ","
        << info.spheres << "," << info.surface_z_m << "," << info.bulk_density_kg_per_m3 << "," << dt << "," << pass_m
        << "," << pass_m / units::kph_to_m_per_s(t.speed_kph) << ",";
      if (run.steady.window) {
        const SteadyWindow& w = *run.steady.window;
        o << "yes," << w.mean / 1000 << "," << w.ci_low / 1000 << "," << w.ci_high / 1000 << "," << w.t_begin_s << ","
          << w.t_end_s << ",";
      } else {
        o << "no,,,,,,";
      }
      o << second_half_mean(run.forces) / 1000 << "," << run.mean_vertical_N / 1000 << "," << run.removed_for_slot
        << "," << bed_wall << "," << bed_cpu << "," << run.wall_s << "," << tine_cpu << "," << threads << ","
        << preset_hash << "," << reason << "," << run.stretch.mean_N / 1000 << "," << run.stretch.ci_low_N / 1000
        << "," << run.stretch.ci_high_N / 1000 << "," << run.stretch.drift_fraction << ",";
      double shank = 0;
      for (std::size_t k = 0; k < run.forces.part_names.size(); ++k)
        if (run.forces.part_names[k] == "shank") shank = run.stretch.part_mean_N[k];
      o << shank / 1000 << "," << info.steps.steps << "," << info.steps.min_step_s << ","
        << info.steps.max_stability_ratio << "," << run.steps.steps << "," << run.steps.min_step_s << ","
        << run.steps.max_stability_ratio << "\n";
      PassText text;
      text.row = o.str();
      std::ostringstream sl;
      for (std::size_t i = 0; i < run.forces.t_s.size(); ++i)
        sl << label + rule.suffix << "," << f.particle_radius_m * 1000 << "," << f.bin_length_m << "," << f.bin_width_m << "," << d
           << "," << run.forces.t_s[i] << "," << run.forces.draft_N[i] / 1000 << "\n";
      text.series = sl.str();
      char line[512];
      std::snprintf(line, sizeof line, "depth %.0f cm: %ld steps, shortest %.3g s, step / stable step up to %.2f\n", d,
                    run.steps.steps, run.steps.min_step_s, run.steps.max_stability_ratio);
      text.note = line;
      std::snprintf(line, sizeof line,
                    "depth %.0f cm: stretch %.3f kN [%.3f, %.3f] drift %.3f; detector %s %.3f kN, pass %.1f s wall %.1f s "
                    "CPU %s\n",
                    d, run.stretch.mean_N / 1000, run.stretch.ci_low_N / 1000, run.stretch.ci_high_N / 1000,
                    run.stretch.drift_fraction, run.steady.window ? "steady" : "NO steady state,",
                    run.steady.window ? run.steady.window->mean / 1000 : second_half_mean(run.forces) / 1000,
                    run.wall_s, tine_cpu, reason.c_str());
      text.note += line;
      std::fputs(text.note.c_str(), stderr);
      return text;
    };
    // A pass's entry in the cache, keyed by the whole variant, the treatment and the label.
    // Job j: depth j / rules, pass rule j % rules.
    const int n_rules = static_cast<int>(rules.size());
    const auto depth_of = [&](int j) { return depths.at(static_cast<std::size_t>(j / n_rules)); };
    const auto rule_of = [&](int j) -> const PassRule& { return rules.at(static_cast<std::size_t>(j % n_rules)); };
    const auto entry = [&](int j) {
      const double d = depth_of(j);
      return *cache / ("convergence_" +
                       fnv1a_hex(cache_key({{"kind", "convergence-pass/1"},
                                            {"variant", variant},
                                            {"speed_kph", key_number(t.speed_kph)},
                                            {"rake_deg", key_number(t.rake_deg)},
                                            {"depth_cm", key_number(d)},
                                            {"label", label + rule_of(j).suffix},
                                            {"model_source", model_source_id()}})) +
                       ".txt");
    };
    const int n = static_cast<int>(depths.size()) * n_rules;
    Passes passes(n, entry, get_bed, [&](int j) { return pass(depth_of(j), rule_of(j)); });
    if (team.size() > 1) {
      std::filesystem::create_directories(*cache);
      const auto shared = dist::share(team, passes, [&](const dist::Event& e) {
        if (e.kind == dist::Event::Kind::finished)
          std::fprintf(stderr, "rank %d: depth %g cm%s passed in %.1f s\n", e.rank, depth_of(e.job),
                       rule_of(e.job).suffix.c_str(), e.seconds);
        else if (e.kind == dist::Event::Kind::failed)
          std::fprintf(stderr, "rank %d failed: %s\n", e.rank, e.text.c_str());
      });
      if (!team.root()) {
        std::filesystem::remove(ckpt);
        return 0;
      }
      for (const auto& r : shared.ranks)
        std::fprintf(stderr, "rank %d (%s): %zu passes in %.1f s; bed %.1f s, waiting at the end %.1f s, %.1f s in all\n",
                     r.rank, r.host.c_str(), r.jobs_run.size(), r.run_s, r.prepare_s, r.wait_s, r.wall_s);
      for (const int silent : shared.silent_ranks)
        std::fprintf(stderr, "rank %d sent no report (it died?): rank 0 passes what it left\n", silent);
    }

    write_header_if_new(out,
                        "label,radius_mm,bin_length_m,bin_width_m,bed_height_m,speed_kph,rake_deg,depth_cm,"
                        "particles,spheres,surface_z_m,bulk_density_kg_per_m3,dt_s,pass_m,pass_s,steady,draft_kN,"
                        "ci_low_kN,ci_high_kN,window_begin_s,window_end_s,second_half_mean_kN,vertical_kN,"
                        "removed_for_slot,bed_wall_s,bed_cpu_s,tine_wall_s,tine_cpu_s,threads,preset_hash,reason,"
                        "stretch_kN,stretch_ci_low_kN,stretch_ci_high_kN,stretch_drift,shank_kN,bed_steps,bed_min_step_s,"
                        "bed_max_stability_ratio,pass_steps,pass_min_step_s,pass_max_stability_ratio");
    std::optional<std::ofstream> series;
    if (a.count("series")) {
      write_header_if_new(a.at("series"), "label,radius_mm,bin_length_m,bin_width_m,depth_cm,t_s,draft_kN");
      series.emplace(a.at("series"), std::ios::app);
    }
    // In depth order (each depth's rules in turn): from the cache when a rank (or an earlier run)
    // stored it, else passed here.
    for (int j = 0; j < n; ++j) {
      PassText text;
      if (!cache) {
        text = pass(depth_of(j), rule_of(j));
      } else {
        if (!passes.stored(j)) passes.run(j);
        text = entry_from(slurp(entry(j)));
      }
      std::ofstream(out, std::ios::app) << text.row;
      if (series) *series << text.series;
    }
    std::filesystem::remove(ckpt);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scenario_convergence: %s\n", e.what());
    return 2;
  }
}

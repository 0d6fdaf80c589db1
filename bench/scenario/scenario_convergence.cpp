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
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "draftlab/core/treatment.hpp"
#include "draftlab/core/units.hpp"
#include "draftlab/scenario/cache.hpp"
#include "draftlab/scenario/fidelity.hpp"
#include "draftlab/scenario/soil.hpp"
#include "draftlab/scenario/soil_bin.hpp"
#include "key_value_args.hpp"

using namespace draftlab;
using namespace draftlab::scenario;
using draftlab::bench::list;
using draftlab::bench::number;
using draftlab::bench::parse_args;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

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
            "frictionless_walls", "step_fraction", "stable_fraction", "pass_stable_fractions", "pass_steps_s"});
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
    const double cpu0 = cpu_seconds();
    const auto w0 = std::chrono::steady_clock::now();
    Bed bed = make_bed(f, contact, threads);
    const double bed_wall = since(w0), bed_cpu = cpu_seconds() - cpu0;
    const BedInfo info = bed.info;
    std::fprintf(stderr,
                 "bed: %ld particles, surface %.4f m, %.0f kg/m3, %.1f s wall, %.1f s CPU; %ld steps, shortest %.3g s "
                 "(preset %.3g s), step / stable step up to %.2f\n",
                 info.particles, info.surface_z_m, info.bulk_density_kg_per_m3, bed_wall, bed_cpu, info.steps.steps,
                 info.steps.min_step_s, bed_time_step_s(f), info.steps.max_stability_ratio);
    const auto ckpt = std::filesystem::temp_directory_path() /
                      ("scenario_convergence_" + std::to_string(::getpid()) + ".dlckpt");
    bed.system.write_checkpoint(ckpt);
    const double dt = bed.system.time_step_s();

    const std::filesystem::path out = a.at("out");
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
    // The passes: the bed's own rule, or one per pass fraction and per fixed step.
    struct PassRule {
      Fidelity f;
      std::string suffix;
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
      rules.push_back({g, text});
    }
    if (rules.empty()) rules.push_back({f, ""});
    for (const PassRule& rule : rules)
      for (double d : depths) {
        const Fidelity& pf = rule.f;
        t.depth_cm = d;
        Bed run_bed{dem::System::read_checkpoint(ckpt), info, bed.soil, bed.steel};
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
          if (pf.stable_step_fraction > 1e8) run_bed.system.set_time_step(bed_time_step_s(pf));
          run = run_tine(run_bed, pf, t, o);
          if (!run.steady.window) reason = run.steady.reason;
        } catch (const std::exception& e) {
          reason = std::string("aborted: ") + e.what();
        }
        const double tine_cpu = cpu_seconds() - c0;
        const double pass_m = treatment_pass_plan(f, t, std::nullopt).travel_m;
        for (char& c : reason)
          if (c == ',' || c == '\n') c = ';';
        std::ofstream o(out, std::ios::app);
        o.precision(6);
        o << label + rule.suffix << "," << f.particle_radius_m * 1000 << "," << f.bin_length_m << ","
          << f.bin_width_m << "," << f.bed_height_m << "," << t.speed_kph << "," << t.rake_deg << "," << d
          << "," << info.particles << "," << info.spheres << "," << info.surface_z_m << ","
          << info.bulk_density_kg_per_m3 << "," << dt << "," << pass_m << ","
          << pass_m / units::kph_to_m_per_s(t.speed_kph) << ",";
        if (run.steady.window) {
          const SteadyWindow& w = *run.steady.window;
          o << "yes," << w.mean / 1000 << "," << w.ci_low / 1000 << "," << w.ci_high / 1000 << ","
            << w.t_begin_s << "," << w.t_end_s << ",";
        } else {
          o << "no,,,,,,";
        }
        o << second_half_mean(run.forces) / 1000 << "," << run.mean_vertical_N / 1000 << ","
          << run.removed_for_slot << "," << bed_wall << "," << bed_cpu << "," << run.wall_s << "," << tine_cpu
          << "," << threads << "," << preset_hash << "," << reason << "," << run.stretch.mean_N / 1000 << ","
          << run.stretch.ci_low_N / 1000 << "," << run.stretch.ci_high_N / 1000 << ","
          << run.stretch.drift_fraction << ",";
        double shank = 0;
        for (std::size_t k = 0; k < run.forces.part_names.size(); ++k)
          if (run.forces.part_names[k] == "shank") shank = run.stretch.part_mean_N[k];
        o << shank / 1000 << "," << info.steps.steps << "," << info.steps.min_step_s << ","
          << info.steps.max_stability_ratio << "," << run.steps.steps << "," << run.steps.min_step_s << ","
          << run.steps.max_stability_ratio << "\n";
        if (series)
          for (std::size_t i = 0; i < run.forces.t_s.size(); ++i)
            *series << label + rule.suffix << "," << f.particle_radius_m * 1000 << "," << f.bin_length_m
                    << "," << f.bin_width_m << "," << d << "," << run.forces.t_s[i] << ","
                    << run.forces.draft_N[i] / 1000 << "\n";
        std::fprintf(stderr, "depth %.0f cm: %ld steps, shortest %.3g s, step / stable step up to %.2f\n", d,
                     run.steps.steps, run.steps.min_step_s, run.steps.max_stability_ratio);
        std::fprintf(stderr,
                     "depth %.0f cm: stretch %.3f kN [%.3f, %.3f] drift %.3f; detector %s %.3f kN, pass %.1f "
                     "s wall %.1f s CPU %s\n",
                     d, run.stretch.mean_N / 1000, run.stretch.ci_low_N / 1000, run.stretch.ci_high_N / 1000,
                     run.stretch.drift_fraction, run.steady.window ? "steady" : "NO steady state,",
                     run.steady.window ? run.steady.window->mean / 1000 : second_half_mean(run.forces) / 1000,
                     run.wall_s, tine_cpu, reason.c_str());
      }
    std::filesystem::remove(ckpt);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scenario_convergence: %s\n", e.what());
    return 2;
  }
}

// The soil bin and tine at the `check` preset (`fast`'s particles and soil in a 0.8 m bin with a
// 0.25 m bed). Its bed is made once (checkpointed in the build folder, with the default
// calibration, as predict makes it) and read back by every test here and by CliDemSim.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "draftlab/core/error.hpp"
#include "draftlab/scenario/dem_model.hpp"
#include "draftlab/scenario/soil_bin.hpp"

using namespace draftlab::scenario;
using draftlab::Treatment;

namespace {

const std::filesystem::path kCache = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "dem_cache";

DemDraftModel model(std::optional<std::filesystem::path> calibration = std::nullopt,
                    const std::filesystem::path& cache_dir = kCache) {
  DemModelOptions o;
  o.fidelity = "check";
  o.cache_dir = cache_dir;
  o.calibration = calibration;
  o.engine_version = "test";
  return DemDraftModel(o);
}

Treatment treatment(double speed_kph, double rake_deg, double depth_cm) {
  Treatment t;
  t.speed_kph = speed_kph;
  t.rake_deg = rake_deg;
  t.depth_cm = depth_cm;
  return t;
}

double draft_kN(const DemDraftModel& m, double speed, double rake, double depth) {
  const auto p = m.predict(treatment(speed, rake, depth), {});
  std::printf("%g km/h rake %g depth %g: %.4f kN [%.4f, %.4f], window %.3f-%.3f s\n", speed, rake, depth, p.draft_kN,
              *p.draft_ci_low_kN, *p.draft_ci_high_kN, p.details.at("window_begin_s"), p.details.at("window_end_s"));
  return p.draft_kN;
}

// A small bin of the `fast` preset's particles filled the thesis's way. At 5 m/s a batch clears
// the plate (a diameter, 27.5 mm) in 5.5 ms, the interval between batches: about 8 particles each.
Fidelity small_rate_filled_bin() {
  Fidelity f = fidelity_preset("fast");
  f.bin_length_m = 0.2;
  f.bin_width_m = 0.1;
  f.bin_height_m = 0.2;
  f.bed_height_m = 0.1;
  f.fill_rate_per_s = 1500;
  f.fill_velocity_m_per_s = 5;
  f.symmetric_half = false;  // 0.1 m wide as it stands
  return f;
}

// A small tillage bin of the `fast` preset's particles: 0.6 m long, 0.3 m wide (with `half`, the half
// 0.15 m simulated), the bed 0.2 m deep, filled at `fast`'s rate per m2 of plate (4000/s per 0.4 x
// 0.2 m, Table 5.7). For the standing-tine check, at seconds of CPU a bed.
Fidelity small_tillage_bin(bool half) {
  Fidelity f = fidelity_preset("fast");
  f.bin_length_m = 0.6;
  f.bin_width_m = 0.3;
  f.bin_height_m = 0.3;
  f.bed_height_m = 0.2;
  f.symmetric_half = half;
  f.fill_rate_per_s = 4000 / (0.4 * 0.2) * f.bin_length_m * simulated_width_m(f);
  return f;
}

}  // namespace

TEST(SoilBin, BedIsSettledFlatAndDenserThanLoosePlacement) {
  const Fidelity f = fidelity_preset("check");
  const Bed bed = bed_from_cache(kCache, f, model().contact());  // the bed predict uses
  std::printf("bed: %ld particles, surface %.3f m, bulk density %.0f kg/m3\n", bed.info.particles,
              bed.info.surface_z_m, bed.info.bulk_density_kg_per_m3);
  // Skimmed at the preset's height; the relaxed bed must still cover a 20 cm tine with a
  // particle diameter to spare.
  EXPECT_LE(bed.info.surface_z_m, f.bed_height_m + 2 * f.particle_radius_m);
  EXPECT_GT(bed.info.surface_z_m, 0.20 + 2 * f.particle_radius_m * 1.1);
  // Random packings of spheres lie between loose (solid fraction 0.55) and close (0.64)
  // (Scott & Kilgour 1969); with walls and the core sampled, 0.5-0.66 of 1818 kg/m3.
  EXPECT_GT(bed.info.bulk_density_kg_per_m3, 0.50 * 1818);
  EXPECT_LT(bed.info.bulk_density_kg_per_m3, 0.66 * 1818);
}

// The thesis's way of filling (Tables 5.7, 5.8: a plate on top of the bin making particles at a
// rate, shot downwards), in a small bin of the `fast` preset's particles. The bin is empty until
// the first ones are due, which once crashed the engine's first step.
TEST(SoilBin, RateFilledBedIsMade) {
  const Fidelity f = small_rate_filled_bin();
  const Bed bed = make_bed(f, {});
  std::printf("rate-filled bed: %ld particles (%ld not placed), surface %.3f m, bulk density %.0f kg/m3\n",
              bed.info.particles, bed.info.factory_failed, bed.info.surface_z_m, bed.info.bulk_density_kg_per_m3);
  EXPECT_GT(bed.info.particles, 0);
  // Skimmed at the preset's height (make_bed refuses a bed that settles below it), so the
  // surface of sphere tops lies within a particle diameter of it.
  EXPECT_LE(bed.info.surface_z_m, f.bed_height_m + 2 * f.particle_radius_m * 1.1);
  EXPECT_GT(bed.info.surface_z_m, f.bed_height_m - 2 * f.particle_radius_m * 1.1);
}

// A killed bed resumes from its last save and comes out as the bed made in one go: the engine
// restarts bitwise and the factory's random stream is carried, so nothing of the run is lost
// but the steps after the save. Killed twice: during the fill and during the relax (after the
// "settled" save); then a damaged save is ignored and the bed made anew.
TEST(SoilBin, KilledBedResumesFromItsSaveAsTheBedMadeInOneGo) {
  const Fidelity f = small_rate_filled_bin();
  const Bed once = make_bed(f, {}, 1);

  const auto dir = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "bed_saves";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const BedSaves saves{dir / "bed.partial", 0};  // a save at every fill batch
  struct Killed {};
  auto kill_at = [](std::string stage, int calls) {
    return [stage, calls, seen = 0](const std::string& s, double) mutable {
      if (s == stage && ++seen == calls) throw Killed{};
    };
  };
  EXPECT_THROW(make_bed(f, {}, 1, kill_at("fill", 5), saves), Killed);
  std::ifstream state(dir / "bed.partial.state");
  std::string first_line, stage_line;
  std::getline(state, first_line);
  std::getline(state, stage_line);
  EXPECT_EQ(stage_line, "stage=fill");
  EXPECT_THROW(make_bed(f, {}, 1, kill_at("relax", 2), saves), Killed);
  state = std::ifstream(dir / "bed.partial.state");
  std::getline(state, first_line);
  std::getline(state, stage_line);
  EXPECT_EQ(stage_line, "stage=settled");
  const Bed resumed = make_bed(f, {}, 1, {}, saves);

  auto same_bed = [](const Bed& a, const Bed& b) {
    EXPECT_EQ(a.info.particles, b.info.particles);
    EXPECT_EQ(a.info.sphere_steps, b.info.sphere_steps);
    EXPECT_EQ(a.info.surface_z_m, b.info.surface_z_m);
    EXPECT_EQ(a.info.bulk_density_kg_per_m3, b.info.bulk_density_kg_per_m3);
    const auto pa = a.system.sphere_positions(), pb = b.system.sphere_positions();
    ASSERT_EQ(pa.size(), pb.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) differ += pa[i] != pb[i];
    EXPECT_EQ(differ, 0u);
  };
  same_bed(once, resumed);

  // A save cut short (its state file truncated): not trusted, the bed is made from the start.
  remove_saved_bed(saves.stem);
  EXPECT_THROW(make_bed(f, {}, 1, kill_at("fill", 3), saves), Killed);
  std::filesystem::resize_file(dir / "bed.partial.state", 40);
  same_bed(once, make_bed(f, {}, 1, {}, saves));
  // A save whose factory stream does not parse: ignored too, not an error.
  remove_saved_bed(saves.stem);
  EXPECT_THROW(make_bed(f, {}, 1, kill_at("fill", 3), saves), Killed);
  {
    std::ifstream in(dir / "bed.partial.state");
    std::string text, l;
    while (std::getline(in, l)) text += (l.rfind("factory_rng=", 0) == 0 ? "factory_rng=damaged" : l) + "\n";
    std::ofstream(dir / "bed.partial.state") << text;
  }
  same_bed(once, make_bed(f, {}, 1, {}, saves));
  remove_saved_bed(saves.stem);
  EXPECT_FALSE(std::filesystem::exists(dir / "bed.partial.state"));
}

TEST(SoilBin, TineStandingStillFeelsNoNetTravelForce) {
  // A tine standing in a settled bed: the soil is filled and settled around it (a slot cut into
  // a settled bed leaves it touching nothing: the cohesive soil stands the slot's walls, which
  // would make "no force" true for want of contact). In the small bin, rake 45 at 10 cm; the
  // moving tine for comparison at 3 km/h on the `check` bed of the same soil.
  const DemDraftModel m = model();
  const Fidelity f = small_tillage_bin(false);  // whole, as `fast` is
  const Treatment t = treatment(3, 45, 10);
  const Fidelity moving_f = fidelity_preset("check");
  Bed bed = bed_from_cache(kCache, moving_f, m.contact());
  // The small bin's relaxed surface without a tine: within a particle radius below its skim.
  const StandingTineRun st = stand_tine_in_bed(f, m.contact(), t, f.bed_height_m - f.particle_radius_m, 0.15);
  const ForceSeries& s = st.run.forces;
  double net = 0, front = 0, back = 0, vertical = 0;
  const std::size_t half = s.draft_N.size() / 2;
  const double n = static_cast<double>(s.draft_N.size() - half);
  for (std::size_t i = half; i < s.draft_N.size(); ++i) {
    net += s.draft_N[i] / n;
    front += s.draft_front_N[i] / n;
    back += s.draft_back_N[i] / n;
    vertical += s.vertical_N[i] / n;
  }
  const TineRun moving = run_tine(bed, moving_f, t);
  const double moving_N = moving.stretch.mean_N;
  std::printf("standing at %.1f cm: net travel %.2f N (front faces %.2f, back faces %.2f), vertical %.2f N, %d "
              "contacts; moving: %.1f N (%d contacts)\n",
              st.depth_cm, net, front, back, vertical, st.run.contacts_at_end, moving_N, moving.contacts_at_end);
  // The soil touches it (a slot would leave it touching none).
  EXPECT_GE(st.run.contacts_at_end, 2);
  // The soil that settled onto the working face (it looks forward and up) rests on it: the
  // face is pushed back.
  EXPECT_GT(front, 0.0);
  // Rankine: the earth pressure at rest on a face is K0 / Kp = (1 - sin phi)^2 / (1 + sin phi)
  // = 0.29 of the passive pressure a moving tine meets (phi = atan 0.4, the static friction);
  // a standing tine feels at most that, unbalanced, on one side.
  EXPECT_GT(moving_N, 0.0);
  EXPECT_LT(std::abs(net), 0.29 * moving_N);
}

// The symmetric half against the full bin: bench/scenario/symmetry.sh (six beds; at `fast`'s
// particles the half draws 35 % more, so it is no test that can pass: docs/studies 2026-12-21 tine
// geometry). The half's geometry: Tine.HalfTineIsClosedAndHalfTheVolume, PassPlan.StlCutAt*.

TEST(SoilBin, DeeperIsHigherBeyondTheShallowerPassesInterval) {
  // Draft rises with working depth (thesis Appendix B at every rake and speed; Godwin & O'Dogherty
  // 2007's depth-squared terms): at 15 cm beyond the 10 cm pass's 95 % interval, rake 45, 5 km/h.
  // (Speed's inertial term, ~rho v^2 w d = 10 N from 3 to 5 km/h here, is below one check bed's
  // interval, +-30-70 N: it and the rake trends are in bench/scenario/tine_trends.sh.)
  const DemDraftModel m = model();
  const auto shallow = m.predict(treatment(5, 45, 10), {});
  EXPECT_GT(draft_kN(m, 5, 45, 15), *shallow.draft_ci_high_kN);
}

// Every step of a pass is within the contacts' stable step (velocity Verlet's limit for a sphere's
// damped rotation against its stiffest contacts, dem::System::contact_time_step_s, checked against
// the exact limit by ContactTimeStep.*), and no step is longer than the preset's fraction of the
// Rayleigh step. (The bed's fill, shot in at 20 m/s, can pass it for the one step of an impact
// before the rule shortens the next: its ratio is reported, not asserted.)
TEST(SoilBin, EveryStepOfThePassIsWithinTheContactsStableStep) {
  const DemDraftModel m = model();
  const auto p = m.predict(treatment(5, 45, 15), {});
  std::printf("pass: step / stable step up to %.3f; bed: %.3f; shortest step %.3g s (preset %.3g s)\n",
              p.details.at("pass_max_stability_ratio"), p.details.at("bed_max_stability_ratio"),
              p.details.at("min_time_step_s"), bed_time_step_s(fidelity_preset("check")));
  EXPECT_GT(p.details.at("pass_max_stability_ratio"), 0);
  EXPECT_LT(p.details.at("pass_max_stability_ratio"), 1);
  EXPECT_LE(p.details.at("min_time_step_s"), bed_time_step_s(fidelity_preset("check")));
}

// The effects the loop puts into the DEM, on the shared bed. Soil-tine adhesion adds to the draft
// (an adhesion term adds to a tine's draft, McKyes 1985), and so does a layer bonding twice as
// strongly below 8 cm (a cohesion term in every failure-wedge model, Godwin & O'Dogherty 2007):
// "more" is beyond the plain pass's 95 % interval. The layered bed is the shared bed with every
// particle whose centre lies deeper than the layer's depth given the layer's soil.
TEST(SoilBin, ToolAdhesionAddsToTheDraftAndALayeredBedTakesItsSoilBelowTheDepth) {
  const DemDraftModel plain = model();
  const auto base = plain.predict(treatment(5, 45, 15), {});  // DeeperIsHigher's pass, from the cache
  DemModelOptions o;
  o.fidelity = "check";
  o.cache_dir = kCache;
  o.engine_version = "test";
  o.tool_adhesion_kPa = 10;
  const auto sticky = DemDraftModel(o).predict(treatment(5, 45, 15), {});
  std::printf("plain %.4f kN [%.4f, %.4f]; tool adhesion 10 kPa: %.4f kN\n", base.draft_kN, *base.draft_ci_low_kN,
              *base.draft_ci_high_kN, sticky.draft_kN);
  EXPECT_GT(sticky.draft_kN, *base.draft_ci_high_kN);
  o.tool_adhesion_kPa.reset();
  o.layer = DemModelOptions::Layer{8, 2};
  const auto layered_draft = DemDraftModel(o).predict(treatment(5, 45, 15), {});
  std::printf("layer x2 below 8 cm: %.4f kN\n", layered_draft.draft_kN);
  EXPECT_GT(layered_draft.draft_kN, *base.draft_ci_high_kN);

  Fidelity f = fidelity_preset("check");
  const Bed one_soil = bed_from_cache(kCache, f, plain.contact());
  f.layer_depth_m = 0.08;
  f.layer_surface_energy_ratio = 2;
  const Bed layered = bed_from_cache(kCache, f, plain.contact());
  ASSERT_GE(layered.layer, 0);
  const auto z = one_soil.system.sphere_positions();
  const auto m = layered.system.sphere_materials();
  const double below_z = one_soil.info.surface_z_m - f.layer_depth_m;
  long deep = 0, in_layer = 0;
  for (const auto& p : z) deep += p.z() < below_z;
  for (auto k : m) in_layer += k == layered.layer;
  std::printf("one-soil bed: %ld of %zu sphere centres below %.3f m; layered bed: %ld in the layer's soil\n", deep,
              z.size(), below_z, in_layer);
  EXPECT_EQ(in_layer, deep);  // the same bed, the layer given before its relax
  EXPECT_EQ(m.size(), z.size());

  // A layer outside the bed, and negative adhesion, are refused naming the field.
  o.layer.reset();
  o.tool_adhesion_kPa = -1;
  EXPECT_THROW(DemDraftModel{o}, draftlab::InputError);
  o.tool_adhesion_kPa.reset();
  o.layer = DemModelOptions::Layer{30, 2};
  EXPECT_THROW(DemDraftModel{o}, draftlab::InputError);
}

TEST(SoilBin, CachedPredictionIsReusedAndAChangedParameterIsNot) {
  // A result cache of its own holding only the shared beds (bed_HASH.dlckpt and its HASH.txt):
  // in the shared one a rerun of the suite would find the wider tine's result of the last run.
  namespace fs = std::filesystem;
  const fs::path own = kCache.parent_path() / "dem_cache_reuse";
  fs::remove_all(own);
  fs::create_directories(own);
  fs::create_directories(kCache);  // run first, it finds no bed and makes its own
  for (const auto& e : fs::directory_iterator(kCache)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("bed_", 0) != 0 || e.path().extension() != ".dlckpt") continue;
    fs::copy_file(e.path(), own / name);
    const std::string info = name.substr(4, name.size() - 4 - 7) + ".txt";
    if (fs::exists(kCache / info)) fs::copy_file(kCache / info, own / info);
  }
  const DemDraftModel m = model(std::nullopt, own);
  const double first = draft_kN(m, 5, 60, 10);  // computed here, on the shared bed
  const int computed = m.stats().computed;
  EXPECT_EQ(draft_kN(m, 5, 60, 10), first);
  EXPECT_EQ(m.stats().computed, computed);  // reused
  EXPECT_GE(m.stats().reused, 1);
  Treatment wider = treatment(5, 60, 10);
  wider.width_cm = 7.5;
  m.predict(wider, {});
  EXPECT_EQ(m.stats().computed, computed + 1);  // a changed tine width is a new simulation
}

TEST(SoilBin, BadTreatmentsNameTheField) {
  const DemDraftModel m = model();
  auto field_of = [&](const Treatment& t) {
    try {
      m.predict(t, {});
    } catch (const draftlab::InputError& e) {
      return e.where().field;
    }
    return std::string("none");
  };
  EXPECT_EQ(field_of(treatment(3, 50, 15)), "rake_deg");  // no tine with rake 50
  EXPECT_EQ(field_of(treatment(3, 45, 40)), "depth_cm");  // the check bed is skimmed at 25 cm
  EXPECT_THROW(model(std::filesystem::path("/nonexistent/calibration.txt")), draftlab::InputError);
}

// The DEM through the command line, end to end at the `check` preset (`fast`'s particles in a
// small bin): predict --model dem writes
// the library's own number for a treatment and serves a rerun from its cache; calibrate repose
// writes a calibration file that predict reads. (Bad input without a simulation: cli_dem_test.)
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "draftlab/scenario/calibration.hpp"
#include "draftlab/scenario/dem_model.hpp"
#include "child.hpp"
#include "run_process.hpp"
#include "scratch.hpp"

using draftlab::testing::run_process;
using draftlab::testing::slurp_file;
namespace fs = std::filesystem;

namespace {

const fs::path kScratch = fs::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "cli_dem_sim";
// The soil bin tests' cache: the bed checkpoint is shared (hence the dem_bed resource lock).
const fs::path kCache = fs::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "dem_cache";

std::string scratch(const std::string& name, const std::string& content) {
  return draftlab::testing::scratch_file("cli_dem_sim", name, content);
}

double column_value(const std::string& csv_path, const std::string& column, std::size_t row) {
  const auto table = draftlab::csv::read_file(csv_path);
  return std::stod(table.rows.at(row).at(table.require_column(column)));
}

}  // namespace

TEST(CliDemSim, PredictWritesTheLibrarysDraftAndARerunIsServedFromTheCache) {
  // Two blocks of one treatment: one simulation, two rows.
  const auto sheet = scratch("sheet.csv", "block,speed_kph,rake_deg,depth_cm\n1,5,45,15\n2,5,45,15\n");
  const auto out = (kScratch / "dem.csv").string();
  const std::vector<std::string> args = {"predict", "--model", "dem", "--fidelity", "check", "--treatments", sheet,
                                         "--out", out, "--cache", kCache.string()};
  const auto first = run_process(DRAFTLAB_EXE, args);
  ASSERT_EQ(first.exit_status, 0) << first.err;
  const std::string written = slurp_file(out);
  EXPECT_NE(written.find("predicted_low_kN"), std::string::npos) << written;   // the interval
  EXPECT_NE(written.find("window_begin_s"), std::string::npos) << written;     // the measuring stretch
  EXPECT_NE(written.find("shank_kN"), std::string::npos) << written;           // the shank's share
  EXPECT_NE(first.err.find("done in"), std::string::npos) << first.err;        // the study's summary
  const double cli_kN = column_value(out, "predicted_kN", 0);
  EXPECT_EQ(column_value(out, "predicted_kN", 1), cli_kN);
  // The same simulation in the library, as the soil bin tests ran it (engine version "test", so
  // never the CLI's entry): the engine is deterministic (bitwise on any thread count, and a bed
  // read from its checkpoint runs as the bed that wrote it), so another process on the same bed
  // checkpoint gives the same draft. (Once this differed by 1 %: the library's
  // entry had been computed by an older engine in an earlier run of the suite, and the keys did
  // not name the engine's source; they now hold model_source_id().)
  draftlab::scenario::DemModelOptions o;
  o.fidelity = "check";
  o.cache_dir = kCache;
  o.engine_version = "test";
  draftlab::Treatment t;
  t.speed_kph = 5, t.rake_deg = 45, t.depth_cm = 15;
  const auto library = draftlab::scenario::DemDraftModel(o).predict(t, {});
  // Equal to the six significant digits the CSV holds (rounding: at most 5e-6 relative).
  EXPECT_NEAR(cli_kN, library.draft_kN, 5e-6 * library.draft_kN);
  // Specific draft = draft / 5 cm tine width.
  EXPECT_NEAR(column_value(out, "predicted_kN_per_cm", 0), cli_kN / 5, 1e-5 * cli_kN);

  // A rerun with the simulation's entry present writes the same file.
  fs::remove(out);
  const auto again = run_process(DRAFTLAB_EXE, args);
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_EQ(slurp_file(out), written);
}

// A treatment whose pass does not steady is a row that says so, and the study goes on. The
// allowance 0.05 lies between the two passes' drifts (rake 45 at `check`: 20 cm, 3 km/h drifted
// 1.5 %; 10 cm, 6 km/h -15 %, measured 2026-12-25), so one is ready and one is not.
TEST(CliDemSim, ATreatmentThatIsNotSteadyIsARowThatSaysSoAndTheStudyGoesOn) {
  const auto sheet = scratch("unsteady.csv", "block,speed_kph,rake_deg,depth_cm\n1,6,45,10\n1,3,45,20\n");
  const auto out = (kScratch / "unsteady_dem.csv").string();
  const std::vector<std::string> args = {"predict", "--model", "dem", "--fidelity", "check", "--steady-drift", "0.05",
                                         "--treatments", sheet, "--out", out, "--cache", kCache.string()};
  const auto first = run_process(DRAFTLAB_EXE, args);
  EXPECT_EQ(first.exit_status, 1) << first.err;  // written, and still a failure
  EXPECT_NE(first.err.find("1 treatment not ready"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("speed=6 km/h"), std::string::npos) << first.err;
  const auto table = draftlab::csv::read_file(out);
  ASSERT_EQ(table.rows.size(), 2u);
  const auto why = table.require_column("not_ready");
  EXPECT_EQ(table.cell(0, table.require_column("predicted_kN")), "");
  EXPECT_NE(table.cell(0, why).find("not steady"), std::string::npos);
  EXPECT_GT(column_value(out, "predicted_kN", 1), 0.0);  // the other treatment went on
  EXPECT_EQ(table.cell(1, why), "");
  // The outcome is cached like a figure: a rerun simulates nothing and writes the same file.
  const std::string written = slurp_file(out);
  fs::remove(out);
  const auto again = run_process(DRAFTLAB_EXE, args);
  EXPECT_EQ(again.exit_status, 1) << again.err;
  EXPECT_NE(again.err.find("0 simulated"), std::string::npos) << again.err;
  EXPECT_EQ(slurp_file(out), written);
}

TEST(CliDemSim, CalibrateGridWritesTheFilePredictReads) {
  // Two rows of Appendix C (thesis runs 9 and 1), beside the thesis's angles.
  const auto grid = scratch("appendix_c.csv",
                            "sim_no,surface_energy_J_m2,restitution,static_friction,rolling_friction,"
                            "angle_of_repose_deg\n9,5,0.2,0.4,0.06,33.6\n1,5,0.1,0.2,0.06,26.75\n");
  const auto cal = (kScratch / "grid_calibration.txt").string();
  const auto grid_out = (kScratch / "grid_runs.csv").string();
  fs::remove(cal);
  // The check preset's one small heap per set: the test is of the path, not the angle.
  const auto r = run_process(DRAFTLAB_EXE, {"calibrate", "repose", "--fidelity", "check", "--target", "34", "--grid",
                                            "--appendix-c", grid, "--grid-out", grid_out, "--out", cal});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto runs = draftlab::csv::read_file(grid_out);
  ASSERT_EQ(runs.rows.size(), 2u);
  EXPECT_EQ(runs.rows[0].at(runs.require_column("thesis_angle_deg")), "33.6");
  const double a9 = std::stod(runs.rows[0].at(runs.require_column("draftlab_angle_deg")));
  const double a1 = std::stod(runs.rows[1].at(runs.require_column("draftlab_angle_deg")));
  // The file holds the row nearest the target.
  const auto c = draftlab::scenario::read_calibration(cal);
  EXPECT_EQ(c.method, "grid");
  EXPECT_EQ(c.simulations, 2);
  EXPECT_NEAR(c.measured_angle_deg, std::abs(a9 - 34) <= std::abs(a1 - 34) ? a9 : a1, 0.006);  // printed %.2f
  EXPECT_NEAR(c.contact.restitution, std::abs(a9 - 34) <= std::abs(a1 - 34) ? 0.2 : 0.1, 1e-12);

  // predict reads it (a rake without a tine then stops it before any simulation: exit 2).
  const auto sheet = scratch("rake50.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,50,15\n");
  const auto p = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", sheet, "--out",
                                            (kScratch / "unused.csv").string(), "--calibration", cal});
  EXPECT_EQ(p.exit_status, 2) << p.err;
  EXPECT_NE(p.err.find("rake_deg"), std::string::npos) << p.err;  // not a calibration error

  // The optimiser started at the grid's best set with its angle as the target meets it with its
  // first simulation (the experiment is deterministic) and writes that set.
  const auto opt = (kScratch / "optimiser_calibration.txt").string();
  fs::remove(opt);
  char start[128], target[32];
  std::snprintf(start, sizeof start, "%.17g,%.17g,%.17g,%.17g", c.contact.surface_energy_J_per_m2,
                c.contact.restitution, c.contact.static_friction, c.contact.rolling_friction);
  std::snprintf(target, sizeof target, "%.2f", c.measured_angle_deg);
  const auto o = run_process(DRAFTLAB_EXE, {"calibrate", "repose", "--fidelity", "check", "--target", target, "--start",
                                            start, "--max-runs", "2", "--out", opt});
  ASSERT_EQ(o.exit_status, 0) << o.err;
  const auto oc = draftlab::scenario::read_calibration(opt);
  EXPECT_EQ(oc.method, "nelder-mead");
  EXPECT_EQ(oc.simulations, 1);
  EXPECT_NEAR(oc.contact.restitution, c.contact.restitution, 1e-12);

  // A target no heap reaches (89 deg: a cohesive column stands and counts as 90, a slumped heap
  // of these spheres is far below) with one run allowed: --write-best still writes that run,
  // saying in the file that it missed, and predict can read it.
  const auto best = (kScratch / "best_calibration.txt").string();
  fs::remove(best);
  const auto b = run_process(DRAFTLAB_EXE, {"calibrate", "repose", "--fidelity", "check", "--target", "89", "--start", start,
                                            "--max-runs", "1", "--write-best", "--out", best});
  ASSERT_EQ(b.exit_status, 0) << b.err;
  EXPECT_NE(b.err.find("no run within"), std::string::npos) << b.err;
  EXPECT_NE(slurp_file(best).find("# NOT CONVERGED"), std::string::npos);
  const auto bc = draftlab::scenario::read_calibration(best);
  EXPECT_NEAR(bc.measured_angle_deg, oc.measured_angle_deg, 0.006);  // the same set, the same heap
}

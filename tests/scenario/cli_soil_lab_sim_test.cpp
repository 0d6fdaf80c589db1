// `calibrate soil` end to end on a tiny budget: the table it prints is what `soiltest` gives for
// the calibration file it writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "child.hpp"
#include "run_process.hpp"
#include "scratch.hpp"

using draftlab::testing::run_process;
using draftlab::testing::slurp_file;

namespace {

std::filesystem::path scratch_dir() { return draftlab::testing::scratch_dir("cli_soil_lab_sim"); }

// The number after "KEY": in a JSON text (the first one).
double json_number(const std::string& text, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)")))
    throw std::runtime_error("no " + key + " in\n" + text);
  return std::stod(m[1]);
}

}  // namespace

TEST(CliSoilLabSim, CalibrationTableIsWhatSoiltestGivesForItsFile) {
  const auto d = scratch_dir();
  {
    std::ofstream t(d / "targets.csv", std::ios::trunc);
    t << "target,value,uncertainty,source\nbulk_density_kg_per_m3,1300,30,test\n";
  }
  const auto cal = (d / "soil_cal.txt").string(), table = (d / "table.json").string(),
             density = (d / "density.json").string();
  std::filesystem::remove(cal);
  const auto r = run_process(DRAFTLAB_EXE, {"calibrate", "soil", "--targets", (d / "targets.csv").string(), "--out",
                                            cal, "--json", table, "--lab-size", "small", "--particle-density", "2200",
                                            "--screen", "2", "--max-runs", "2"});
  ASSERT_EQ(r.exit_status, 0) << r.err << r.out;
  std::printf("%s", r.out.c_str());
  const std::string t = slurp_file(table);
  const double achieved = json_number(t, "achieved");
  const auto s = run_process(DRAFTLAB_EXE, {"soiltest", "density", "--calibration", cal, "--json", density});
  ASSERT_EQ(s.exit_status, 0) << s.err << s.out;
  std::printf("%s", s.out.c_str());
  const double measured = json_number(slurp_file(density), "bulk_density_kg_per_m3");
  EXPECT_NEAR(measured, achieved, 1e-9 * achieved);  // the same sample, made again from the file
  EXPECT_NEAR(achieved, 1300, 0.02 * 1300);           // the platen bed made to the target (2 %)
  EXPECT_NE(slurp_file(cal).find("format = draftlab-dem-calibration/2"), std::string::npos);
}

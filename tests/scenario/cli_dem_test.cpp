// The DEM through the command line: bad input is refused with exit status 2 before any
// simulation starts, and the output file is left as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_process.hpp"

using draftlab::testing::run_process;

namespace {

std::string scratch(const std::string& name, const std::string& content) {
  const auto d = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "cli_dem";
  std::filesystem::create_directories(d);
  std::ofstream(d / name, std::ios::trunc) << content;
  return (d / name).string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(CliDem, UnknownRakeIsBadInputAndLeavesTheOutput) {
  const auto t = scratch("rake50.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,50,15\n");
  const auto out = scratch("out_rake.csv", "keep me\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out", out, "--cache",
                                            std::string(DRAFTLAB_BINARY_DIR) + "/test_scratch/cli_dem/cache"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("rake_deg"), std::string::npos) << r.err;
  EXPECT_EQ(read(out), "keep me\n");
}

TEST(CliDem, DepthBeyondTheBinIsBadInput) {
  const auto t = scratch("deep.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,49\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out",
                                            scratch("out_deep.csv", ""), "--cache",
                                            std::string(DRAFTLAB_BINARY_DIR) + "/test_scratch/cli_dem/cache"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("depth_cm"), std::string::npos) << r.err;
}

TEST(CliDem, MissingCalibrationFileIsBadInput) {
  const auto t = scratch("ok.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,15\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out",
                                            scratch("out_cal.csv", ""), "--calibration", "/nonexistent/cal.txt"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/cal.txt"), std::string::npos) << r.err;
}

TEST(CliDem, UnknownFidelityIsBadInput) {
  const auto t = scratch("ok2.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,15\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out",
                                            scratch("out_fid.csv", ""), "--fidelity", "ultra"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--fidelity"), std::string::npos) << r.err;
}

TEST(CliDem, CalibrateRefusesAnImpossibleTargetAndAMissingTest) {
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"calibrate", "repose", "--target", "95"}).exit_status, 2);
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"calibrate", "repose"}).exit_status, 2);  // no --target
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"calibrate", "slump", "--target", "34"}).exit_status, 2);
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"calibrate", "repose", "--target", "34", "--fidelity", "x"}).exit_status, 2);
}

TEST(CliDem, ListModelsShowsTheDemAvailable) {
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--list-models"});
  EXPECT_EQ(r.exit_status, 0);
  const auto at = r.out.find("dem ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("not available", at), std::string::npos) << r.out;
}

// The soil lab through the command line: bad input is refused with exit status 2, naming the
// file, line and field, before any simulation starts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run_process.hpp"
#include "scratch.hpp"

using draftlab::testing::run_process;

namespace {

std::string scratch(const std::string& name, const std::string& content) {
  return draftlab::testing::scratch_file("cli_soil_lab", name, content);
}

}  // namespace

TEST(CliSoilLab, UnknownTestIsBadInput) {
  const auto r = run_process(DRAFTLAB_EXE, {"soiltest", "vane"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("vane"), std::string::npos) << r.err;
}

TEST(CliSoilLab, ConeLargerThanTheBoxIsBadInput) {
  const auto r = run_process(DRAFTLAB_EXE, {"soiltest", "cone", "--cone-diameter-mm", "120", "--container-width-mm", "100"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--container-width-mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("larger than the container"), std::string::npos) << r.err;
}

TEST(CliSoilLab, TwoNormalStressesAreBadInput) {
  const auto r = run_process(DRAFTLAB_EXE, {"soiltest", "shear", "--normal-stresses", "10,20"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--normal-stresses"), std::string::npos) << r.err;
}

TEST(CliSoilLab, BadTargetsNameFileLineAndField) {
  const auto out = scratch("kept_cal.txt", "keep me\n");
  struct Case {
    std::string csv, field;
    int line;
  };
  for (const Case& c : {Case{"target,value,uncertainty\ncohesion_kPa,3,1\ndraft_kN,1.0,0.1\n", "target", 3},
                        Case{"target,value,uncertainty\nbulk_density_kg_per_m3,-1322.5,66\n", "value", 2},
                        Case{"target,value,uncertainty\nfriction_angle_deg,10,-3\n", "uncertainty", 2}}) {
    const auto t = scratch("bad_targets.csv", c.csv);
    const auto r = run_process(DRAFTLAB_EXE, {"calibrate", "soil", "--targets", t, "--out", out});
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find("bad_targets.csv:" + std::to_string(c.line)), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << r.err;
    std::ifstream in(out);
    std::string kept;
    std::getline(in, kept);
    EXPECT_EQ(kept, "keep me");  // nothing written
  }
}

TEST(CliSoilLab, MissingTargetsAndBadLabSizeAreBadInput) {
  auto r = run_process(DRAFTLAB_EXE, {"calibrate", "soil"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--targets"), std::string::npos) << r.err;
  const auto t = scratch("ok_targets.csv", "target,value,uncertainty\ncohesion_kPa,3,1\n");
  r = run_process(DRAFTLAB_EXE, {"calibrate", "soil", "--targets", t, "--lab-size", "huge"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--lab-size"), std::string::npos) << r.err;
}

TEST(CliSoilLab, AnUnknownNormalLawOrAnEepaSettingWithoutItIsBadInput) {
  const auto t = scratch("law_targets.csv", "target,value,uncertainty\ncohesion_kPa,3,1\n");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--normal-law", "eep"}, {"--plasticity-ratio", "0.5"},
        {"--normal-law", "eepa", "--plasticity-ratio", "1.2"}, {"--samples", "0"}}) {
    std::vector<std::string> args{"calibrate", "soil", "--targets", t};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(r.exit_status, 2) << r.err;
    const std::string field = extra[0] == "--normal-law" && extra.size() == 2 ? "--normal-law" : extra[extra.size() - 2];
    EXPECT_NE(r.err.find("field '" + field + "'"), std::string::npos) << r.err;
  }
}

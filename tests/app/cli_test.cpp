#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "run_process.hpp"

using draftlab::testing::run_process;

TEST(Cli, VersionPrintsTheProjectVersion) {
  auto r = run_process(DRAFTLAB_EXE, {"--version"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_EQ(r.out.rfind("draftlab ", 0), 0u);
}

TEST(Cli, HelpListsEverySubcommandAndEachHasHelp) {
  auto r = run_process(DRAFTLAB_EXE, {"--help"});
  ASSERT_EQ(r.exit_status, 0);
  std::size_t listed = 0;
  auto at = r.out.find("Commands:");
  ASSERT_NE(at, std::string::npos);
  std::istringstream lines(r.out.substr(at));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
    std::string name = line.substr(2, line.find(' ', 2) - 2);
    auto h = run_process(DRAFTLAB_EXE, {name, "--help"});
    EXPECT_EQ(h.exit_status, 0) << name;
    EXPECT_NE(h.out.find("--help"), std::string::npos) << name;
    // Qt names the program "<executable_name>" when there is no QCoreApplication object.
    EXPECT_EQ(h.out.rfind("Usage: draftlab " + name + " ", 0), 0u) << h.out.substr(0, 80);
    ++listed;
  }
  EXPECT_GT(listed, 0u);
}

TEST(Cli, UnknownCommandIsBadInput) {
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"frobnicate"}).exit_status, 2);
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {}).exit_status, 2);
}

TEST(Cli, NonNumericOptionIsBadInputNamingTheOption) {
  auto r = run_process(DRAFTLAB_EXE, {"units", "--draft-kN", "lots"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("--draft-kN"), std::string::npos);
}

// 2 kN on the 5 cm thesis tine is 0.4 kN/cm; at 3.6 km/h (1 m/s) it is 2 kW.
TEST(Cli, UnitsConvertsDraft) {
  auto r = run_process(DRAFTLAB_EXE, {"units", "--draft-kN", "2", "--speed-kph", "3.6"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_NE(r.out.find("specific_draft_kN_per_cm=0.4"), std::string::npos);
  EXPECT_NE(r.out.find("drawbar_power_kW=2"), std::string::npos);
}

// The main job of the README on the embedded thesis data. The EDEM row's RMSE 0.0995 kN/cm and
// R^2 0.986 are the thesis's (section 5.5) and the R oracle's (shared/oracle-thesis regression.csv).
TEST(Cli, StudyRunsTheThesisEndToEnd) {
  const std::string out = std::string(DRAFTLAB_BINARY_DIR) + "/test-study";
  auto r = run_process(DRAFTLAB_EXE, {"study", "--out", out});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("96 runs"), std::string::npos);
  EXPECT_NE(r.out.find("(thesis: EDEM),96,0.0995,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(".986"), std::string::npos);
  // Its floor and lack of fit: R, tests/stats/reference/replicate_noise/make_replicate_noise.R
  // (floor_rmse 0.09601, lack_rms 0.02615, F 0.22255 on 24 and 72 df, p_closer 6.2446e-05).
  EXPECT_NE(r.out.find("(thesis: EDEM),96,0.0995,0.0583,-0.0062,0.9860,0.9931,0.0960,0.0262,0.2226,24:72,1,6.24e-05"),
            std::string::npos)
      << r.out;
  for (const char* f : {"/stats.txt", "/stats.json", "/model_errors.csv", "/predicted_mckyes.csv",
                        "/report_analytical/index.html", "/report_file_predicted/index.html",
                        "/loop_analytical.json", "/loop_file_predicted.json", "/loop_analytical/index.html"})
    EXPECT_TRUE(std::ifstream(out + f).good()) << f;
}

TEST(Cli, StudyOnAMissingFileIsBadInput) {
  auto r = run_process(DRAFTLAB_EXE, {"study", "--measured", "/nonexistent.csv", "--out", "/tmp/x-study"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("/nonexistent.csv"), std::string::npos);
}

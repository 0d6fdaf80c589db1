// One model catalogue for every command: `--model dem` is accepted by predict, loop, log,
// compare and study with the DEM's options, each says what the simulations will cost before
// any starts, and --estimate-cost stops there. No simulation runs here: the DEM refuses a rake
// it has no tine for before simulating, which shows the model was made and asked.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <tuple>

#include "run_process.hpp"

namespace {

using draftlab::testing::run_process;
namespace fs = std::filesystem;

const std::string kThesis = std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";

std::string scratch(const std::string& name, const std::string& content) {
  const auto d = fs::temp_directory_path() / "draftlab-model-catalogue";
  fs::create_directories(d);
  if (!content.empty()) std::ofstream(d / name, std::ios::trunc) << content;
  return (d / name).string();
}

// Eight runs at rake 50 deg, which no DEM tine has (the thesis's tines: 30, 45, 60, 75).
std::string rake50_runs() {
  std::string text = "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm\n";
  for (int b = 1; b <= 4; ++b)
    for (int d : {15, 25}) text += std::to_string(b) + ",3,50," + std::to_string(d) + ",0.5\n";
  return scratch("rake50.csv", text);
}

const char* kUnavailable = "not available in this build";

}  // namespace

TEST(ModelCatalogue, LoopAcceptsTheDemWithItsOptionsAndSaysTheCostFirst) {
  const auto json = scratch("loop.json", "");
  fs::remove(json);
  const auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", rake50_runs(), "--model", "dem", "--fidelity", "fast",
                                            "--threads", "1", "--cache", scratch("cache", ""), "--json", json});
  EXPECT_EQ(r.err.find(kUnavailable), std::string::npos) << r.err;
  EXPECT_EQ(r.exit_status, 2) << r.err;                      // the DEM's own refusal: bad input
  EXPECT_NE(r.err.find("rake_deg"), std::string::npos) << r.err;
  const auto cost = r.err.find("tine pass");
  const auto refusal = r.err.find("no tine with rake 50");
  ASSERT_NE(cost, std::string::npos) << r.err;
  EXPECT_LT(cost, refusal) << r.err;                          // the cost is said before it starts
  EXPECT_NE(r.err.find("2 distinct treatments"), std::string::npos) << r.err;  // blocks share a pass
  EXPECT_FALSE(fs::exists(json));
}

TEST(ModelCatalogue, LogAcceptsTheDemAndPredictsTheSheetBeforeThePortOpens) {
  const auto r = run_process(DRAFTLAB_EXE, {"log", "--model", "dem", "--cache", scratch("cache", ""), "--db",
                                            scratch("log.db", ""), "--port", "/nonexistent/tty", "--block", "1",
                                            "--speed-kph", "3", "--rake-deg", "50", "--depth-cm", "15"});
  EXPECT_EQ(r.err.find(kUnavailable), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no dem prediction"), std::string::npos) << r.err;  // asked, and refused the rake
  EXPECT_NE(r.err.find("1 distinct treatment"), std::string::npos) << r.err;
  EXPECT_EQ(r.exit_status, 2) << r.err;  // then the missing port, the user's to fix
  EXPECT_NE(r.err.find("--port"), std::string::npos) << r.err;
}

TEST(ModelCatalogue, CompareAndStudyAcceptTheDem) {
  auto r = run_process(DRAFTLAB_EXE, {"compare", "--measured", rake50_runs(), "--model", "dem", "--cache",
                                      scratch("cache", ""), "--html", scratch("html", "")});
  EXPECT_EQ(r.err.find(kUnavailable), std::string::npos) << r.err;
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("rake_deg"), std::string::npos) << r.err;
  r = run_process(DRAFTLAB_EXE, {"study", "--measured", kThesis, "--model", "dem", "--estimate-cost", "--out",
                                 scratch("study", "")});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("24 distinct treatments"), std::string::npos) << r.err;  // Appendix B: 24 cells
}

TEST(ModelCatalogue, TheCostEstimateCountsEveryBedAndEveryPass) {
  // Source: the `fast` preset (dem/scenario fidelity.cpp) makes 2 beds of one soil and draws every
  // treatment through each; Appendix B has 24 treatments, so 2 beds and 48 passes; --beds 3 gives 3
  // and 72. (The rates are measured on one machine and not asserted here.)
  for (const auto& [beds, want_beds, want_passes] :
       std::vector<std::tuple<std::string, int, int>>{{"", 2, 48}, {"3", 3, 72}}) {
    std::vector<std::string> args{"predict", "--model", "dem", "--fidelity", "fast", "--treatments", kThesis,
                                  "--out", scratch("never.csv", ""), "--estimate-cost"};
    if (!beds.empty()) args.insert(args.end(), {"--beds", beds});
    const auto r = run_process(DRAFTLAB_EXE, args);
    ASSERT_EQ(r.exit_status, 0) << r.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, std::regex("([0-9]+) beds? of [0-9]+ spheres .* and ([0-9]+) tine pass")))
        << r.err;
    EXPECT_EQ(std::stoi(m[1].str()), want_beds) << r.err;
    EXPECT_EQ(std::stoi(m[2].str()), want_passes) << r.err;
  }
}

TEST(ModelCatalogue, SoilGivenToTheDemIsSaidToBeIgnored) {
  const auto soil = scratch("soil.csv", "key,value\ncohesion_kPa,10\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--soil", soil, "--treatments", kThesis,
                                            "--out", scratch("never2.csv", ""), "--estimate-cost"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("dem ignores --soil"), std::string::npos) << r.err;
}

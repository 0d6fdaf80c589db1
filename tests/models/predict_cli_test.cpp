#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "run_process.hpp"

using draftlab::testing::run_process;
namespace fs = std::filesystem;

namespace {

const std::string kThesis =
    std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";

fs::path scratch(const std::string& name) {
  const auto dir = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "models" / "scratch";
  fs::create_directories(dir);
  return dir / name;
}

std::string write(const std::string& name, const std::string& text) {
  const auto p = scratch(name);
  std::ofstream(p) << text;
  return p.string();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(PredictCli, PredictsEveryRowOfTheThesisDataWithEachModel) {
  for (const char* model : {"mckyes", "mckyes-perumpral", "godwin", "asabe", "asabe-chisel", "analytical"}) {
    const auto out = scratch(std::string("thesis_") + model + ".csv").string();
    const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", model, "--treatments", kThesis, "--out",
                                              out, "--tractor-pto-kW", "45"});
    ASSERT_EQ(r.exit_status, 0) << model << r.err;
    const auto t = draftlab::csv::read_file(out);
    ASSERT_EQ(t.rows.size(), 96u) << model;
    EXPECT_EQ(t.cell(95, 0), "4");  // the input's last row is block 4
    EXPECT_TRUE(t.column("tractor_share"));
    for (std::size_t i = 0; i < t.rows.size(); ++i)
      EXPECT_GT(t.number(i, t.require_column("predicted_kN")), 0.0);
  }
}

TEST(PredictCli, ScoresAgainstAMeasuredColumn) {
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "asabe", "--treatments", kThesis, "--out",
                                            "-", "--score-against", "measured_kN_per_cm"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("model=asabe n=96 rmse_kN_per_cm="), std::string::npos) << r.err;
  // The runs about their treatment means, 0.0960 kN/cm (R: tests/stats/reference/replicate_noise/),
  // and ASABE D497 predicts once per treatment, so its miss is split off too.
  EXPECT_NE(r.err.find(" replicate_floor_rmse=0.0960 lack_of_fit_rms="), std::string::npos) << r.err;
  EXPECT_EQ(r.out.rfind("block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm,predicted_kN", 0), 0u);
}

// `--model dem` is the DEM of dem/scenario now (no longer a placeholder that errors): its command
// line is tested in tests/scenario/cli_dem_test.cpp (bad input) and cli_dem_sim_test.cpp (a run).

TEST(PredictCli, BadInputIsExitTwoAndLeavesTheOutputAlone) {
  const auto out = scratch("kept.csv");
  std::ofstream(out) << "precious\n";
  struct Case {
    std::vector<std::string> args;
    std::string expect_in_err;
  };
  const std::string no_rake = write("no_rake.csv", "block,speed_kph,depth_cm\n1,3,15\n");
  const std::string word = write("word.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,30,15\n1,3,thirty,15\n");
  const std::string negative = write("negative.csv", "speed_kph,rake_deg,depth_cm\n3,30,-15\n");
  const std::string bad_soil = write("bad_soil.csv", "key,value\ncohesion_kPa,3\nstickiness,2\n");
  const std::vector<Case> cases = {
      {{"--model", "frobnicate", "--treatments", kThesis}, "unknown model"},
      {{"--treatments", no_rake}, "rake_deg"},
      {{"--treatments", word}, ":3: field 'rake_deg'"},
      {{"--treatments", negative}, "depth_cm"},
      {{"--treatments", kThesis, "--soil", bad_soil}, "bad_soil.csv:3: field 'key'"},
      {{"--treatments", kThesis, "--power-delivery-efficiency", "1.5"}, "--power-delivery-efficiency"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"predict", "--out", out.string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(r.exit_status, 2) << c.expect_in_err << r.err;
    EXPECT_NE(r.err.find(c.expect_in_err), std::string::npos) << r.err;
    EXPECT_EQ(slurp(out), "precious\n");
  }
}

TEST(PredictCli, SoilFileChangesThePrediction) {
  // Source: with gamma d^2 N_gamma and c d N_c both positive, a ten times stronger soil
  // (cohesion 30 instead of 3 kPa) needs more draft for every treatment.
  const auto soil = write("strong_soil.csv", "key,value\ncohesion_kPa,30\n");
  const auto weak = scratch("weak_out.csv").string();
  const auto strong = scratch("strong_out.csv").string();
  ASSERT_EQ(
      run_process(DRAFTLAB_EXE, {"predict", "--model", "godwin", "--treatments", kThesis, "--out", weak})
          .exit_status,
      0);
  ASSERT_EQ(run_process(DRAFTLAB_EXE, {"predict", "--model", "godwin", "--treatments", kThesis, "--out",
                                       strong, "--soil", soil})
                .exit_status,
            0);
  const auto a = draftlab::csv::read_file(weak);
  const auto b = draftlab::csv::read_file(strong);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const auto col = a.require_column("predicted_kN");
  for (std::size_t i = 0; i < a.rows.size(); ++i) EXPECT_GT(b.number(i, col), a.number(i, col));
}

// draftlab loop end to end on the command line: the JSON's shape, its numbers against an
// independent computation from the input file, and bad input.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "run_process.hpp"

namespace {

using draftlab::testing::run_process;

const std::string kThesis = std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";
const std::string kAttained = std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_attained_depth.csv";

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "draftlab-loop-cli";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

QJsonObject read_json(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return QJsonDocument::fromJson(QByteArray::fromStdString(ss.str())).object();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(LoopCli, ThesisAgainstItsEdemColumnWritesTheIssuesJson) {
  const std::string json = temp_path("thesis-edem.json");
  const auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", kThesis, "--predicted", kThesis, "--attained",
                                            kAttained, "--json", json});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto o = read_json(json);
  EXPECT_EQ(o["n_runs"].toInt(), 96);
  for (const char* k : {"model", "before", "calibrated", "after", "effects", "rejected"}) EXPECT_TRUE(o.contains(k)) << k;
  for (const char* k : {"rmse", "mae", "bias", "r2", "cv_rmse"}) {
    EXPECT_TRUE(o["before"].toObject()[k].isDouble()) << k;
    EXPECT_TRUE(o["after"].toObject()[k].isDouble()) << k;
  }
  EXPECT_TRUE(o["calibrated"].toObject()["parameters"].toObject().contains("strength_scale"));
  // Before = the EDEM column as given: its RMSE, bias and 1:1 R^2 computed here straight from
  // Appendix B. (A fixed prediction has nothing fitted, so its cv_rmse is its rmse.)
  const auto table = draftlab::csv::read_file(kThesis);
  const auto m = table.require_column("measured_kN_per_cm"), p = table.require_column("predicted_kN_per_cm");
  double ss = 0, sum = 0, mean = 0;
  const double n = static_cast<double>(table.rows.size());
  for (std::size_t i = 0; i < table.rows.size(); ++i) mean += table.number(i, m) / n;
  double ss_tot = 0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const double e = table.number(i, m) - table.number(i, p);
    ss += e * e;
    sum += e;
    ss_tot += (table.number(i, m) - mean) * (table.number(i, m) - mean);
  }
  const auto before = o["before"].toObject();
  EXPECT_NEAR(before["rmse"].toDouble(), std::sqrt(ss / n), 1e-12);
  EXPECT_NEAR(before["cv_rmse"].toDouble(), std::sqrt(ss / n), 1e-12);
  EXPECT_NEAR(before["bias"].toDouble(), sum / n, 1e-12);
  EXPECT_NEAR(before["r2"].toDouble(), 1.0 - ss / ss_tot, 1e-12);
  // Every effect of the library is either added or rejected with a reason.
  EXPECT_EQ(o["effects"].toArray().size() + o["rejected"].toArray().size(), 7);
  for (const auto& e : o["effects"].toArray()) {
    const auto ev = e.toObject()["evidence"].toObject();
    EXPECT_LT(ev["cv_rmse_after"].toDouble(), ev["cv_rmse_before"].toDouble());
    EXPECT_LT(ev["p"].toDouble(), 0.01);
  }
  EXPECT_EQ(o["runs"].toArray().size(), 96);
}

TEST(LoopCli, MissingMeasuredColumnIsBadInputNamingFileAndColumnAndLeavesTheJsonAlone) {
  const std::string bad = temp_path("no-measured.csv");
  std::ofstream(bad) << "block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n1,3,30,15,0.4\n";
  const std::string json = temp_path("kept.json");
  std::ofstream(json) << "old";
  const auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", bad, "--predicted", bad, "--json", json});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("no-measured.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("measured_kN_per_cm"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(json), "old");
}

TEST(LoopCli, NonNumericCellIsBadInputNamingTheLine) {
  const std::string bad = temp_path("bad-cell.csv");
  std::ofstream(bad) << "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm,predicted_kN_per_cm\n1,3,30,15,0.4,0.4\n"
                        "1,3,30,25,lots,0.9\n";
  const auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", bad, "--predicted", bad, "--json", temp_path("x.json")});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find(":3"), std::string::npos) << r.err;
}

TEST(LoopCli, ModelAndPredictedTogetherOrUnknownEffectAreBadInput) {
  const std::string json = temp_path("y.json");
  auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", kThesis, "--predicted", kThesis, "--model", "mckyes", "--json", json});
  EXPECT_EQ(r.exit_status, 2);
  r = run_process(DRAFTLAB_EXE, {"loop", "--measured", kThesis, "--predicted", kThesis, "--effects", "gremlins", "--json", json});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("gremlins"), std::string::npos);
  r = run_process(DRAFTLAB_EXE, {"loop", "--measured", kThesis, "--model", "no-such-model", "--json", json});
  EXPECT_EQ(r.exit_status, 2);
}

TEST(LoopCli, AttainedSideTableWithoutTheRunsLevelsIsBadInput) {
  const std::string side = temp_path("attained-short.csv");
  std::ofstream(side) << "rake_deg,nominal_depth_cm,attained_depth_cm\n30,15,15\n";
  const auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", kThesis, "--predicted", kThesis, "--attained", side,
                                            "--json", temp_path("z.json")});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("attained_depth_cm"), std::string::npos) << r.err;
}

}  // namespace

TEST(LoopCli, APredictionsFileWithAnEmptyBlockJoinsAsCompareJoinsIt) {
  // One join rule (stats/prediction_table.hpp): a row with an empty block holds for every
  // block. Predictions: 0.5 kN/cm at 15 cm and 1.0 at 25 cm for every block, 1.1 at 25 cm for
  // block 2 alone (a rake of its own); the JSON's "before" RMSE is then the RMSE of measured
  // against these, computed here by hand.
  const std::string predicted = temp_path("empty_block.csv");
  std::ofstream(predicted) << "block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n"
                              ",3,45,15,0.5\n,3,45,25,1.0\n";
  const std::string measured = temp_path("empty_block_measured.csv");
  std::string text = "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm\n";
  double ss = 0.0;
  for (int b = 1; b <= 4; ++b)
    for (int d : {15, 25}) {
      const double m = (d == 15 ? 0.55 : 1.2) + 0.01 * b;
      const double p = d == 15 ? 0.5 : 1.0;
      ss += (m - p) * (m - p);
      text += std::to_string(b) + ",3,45," + std::to_string(d) + "," + std::to_string(m) + "\n";
    }
  std::ofstream(measured) << text;
  const std::string json = temp_path("empty_block.json");
  const auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", measured, "--predicted", predicted, "--json", json,
                                            "--no-calibration", "--effects", "instrument_drift"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NEAR(read_json(json)["before"].toObject()["rmse"].toDouble(), std::sqrt(ss / 8), 1e-5);
  const auto c = run_process(DRAFTLAB_EXE, {"compare", "--measured", measured, "--predicted", predicted, "--html",
                                            temp_path("empty_block_html")});
  EXPECT_EQ(c.exit_status, 0) << c.err;
  // A treatment predicted both for a block and for no block is ambiguous to both: exit 2 naming
  // the field.
  std::ofstream(predicted, std::ios::app) << "2,3,45,25,1.1\n";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"loop", "--measured", measured, "--predicted", predicted, "--json", json},
           {"compare", "--measured", measured, "--predicted", predicted, "--html", temp_path("empty_block_html")}}) {
    const auto x = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(x.exit_status, 2) << x.err;
    EXPECT_NE(x.err.find("'block'"), std::string::npos) << x.err;
  }
}

TEST(LoopCli, AMeasuredFileIsReadAlikeByStatsCompareAndLoop) {
  // One reader (stats/measured_dataset.hpp): a started_at_utc that is no UTC time (line 3) is
  // bad input to every command that reads the file, naming that line and the column.
  const std::string measured = temp_path("bad_time_measured.csv");
  const std::string head = "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm,predicted_kN_per_cm,started_at_utc\n";
  std::string rest;  // blocks 2 to 4, a day each (the loop needs 8 runs)
  for (int b = 2; b <= 4; ++b)
    rest += std::to_string(b) + ",3,45,15,0.5" + std::to_string(b) + ",0.5,2026-03-0" + std::to_string(b) +
            "T08:00:00Z\n" + std::to_string(b) + ",3,45,25,1.2" + std::to_string(b) + ",1.0,2026-03-0" +
            std::to_string(b) + "T08:10:00Z\n";
  std::ofstream(measured) << head << "1,3,45,15,0.55,0.5,2026-03-01T08:00:00Z\n1,3,45,25,1.2,1.0,yesterday\n" << rest;
  const auto commands = [&] {
    return std::vector<std::vector<std::string>>{
        {"stats", "--csv", measured, "--terms", "depth"},
        {"loop", "--measured", measured, "--predicted", measured, "--json", temp_path("bad_time.json"),
         "--no-calibration", "--effects", "instrument_drift"},
        {"compare", "--measured", measured, "--predicted", measured, "--html", temp_path("bad_time_html")}};
  };
  for (const auto& args : commands()) {
    const auto x = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(x.exit_status, 2) << args[0] << ": " << x.err;
    EXPECT_NE(x.err.find("bad_time_measured.csv:3"), std::string::npos) << args[0] << ": " << x.err;
    EXPECT_NE(x.err.find("started_at_utc"), std::string::npos) << args[0] << ": " << x.err;
  }
  // The same file with the time written as UTC is read by all three.
  std::ofstream(measured) << head << "1,3,45,15,0.55,0.5,2026-03-01T08:00:00Z\n1,3,45,25,1.2,1.0,2026-03-01T08:10:00Z\n"
                          << rest;
  for (const auto& args : commands()) {
    const auto x = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(x.exit_status, 0) << args[0] << ": " << x.err;
  }
}

// A calibration the data push to the end of its range says so: the DEM's stable-step Appendix B
// table at `fast` (bench/scenario/results, docs/studies/2026-12-22-appendix-b-fast-stable-step.md)
// is 5.4 times weaker than the field, beyond the strength scale's range of 0.2-5 (loop/baseline.cpp).
TEST(LoopCli, AParameterAtABoundOfItsRangeIsSaidToBe) {
  const std::string table = std::string(DRAFTLAB_SOURCE_DIR) + "/bench/scenario/results/appendix_b_dem_blind_stable_step.csv";
  const auto r = run_process(DRAFTLAB_EXE, {"loop", "--measured", kThesis, "--predicted", table, "--attained", kAttained,
                                            "--json", temp_path("at-bound.json")});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("strength_scale = 5 +- "), std::string::npos) << r.out;
  const auto line = r.out.substr(r.out.find("strength_scale = 5"));
  EXPECT_NE(line.substr(0, line.find('\n')).find("(at a bound of its range)"), std::string::npos) << r.out;
}

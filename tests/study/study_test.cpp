// draftlab::study: the scores and the errors table `draftlab study` writes (its end-to-end run on
// the thesis data is tests/app's Cli.StudyRunsTheThesisEndToEnd).
#include "draftlab/study/study.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace draftlab::study {
namespace {

// Two treatments, two blocks each: measured 0.5/0.7 at 15 cm and 1.0/1.2 at 25 cm.
stats::MeasuredDataset two_treatments() {
  return stats::parse_measured(
      "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm,attained_depth_cm\n1,3,45,15,0.5,14\n1,3,45,25,1.0,24\n"
      "2,3,45,15,0.7,14\n2,3,45,25,1.2,24\n",
      "m.csv");
}

TEST(Study, ModelsAreAskedForTheAttainedDepthOfEachRun) {
  const auto t = treatments_of(two_treatments());
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[1].depth_cm, 25);
  EXPECT_EQ(t[1].attained_depth_cm, 24);
}

TEST(Study, ScoreIsTheErrorOfEachRunAndTheRunsFloor) {
  // Predicted at each treatment's mean (0.6, 1.1): every run misses by 0.1, so RMSE = MAE = 0.1 and
  // bias 0; the prediction sits at the treatment means, so all of it is the replicate floor
  // (the runs' RMS about their treatment's mean, 0.1).
  const auto s = score("mean", two_treatments(), {0.6, 1.1, 0.6, 1.1});
  EXPECT_EQ(s.errors.n, 4u);
  EXPECT_NEAR(s.errors.rmse, 0.1, 1e-12);
  EXPECT_NEAR(s.errors.mae, 0.1, 1e-12);
  EXPECT_NEAR(s.errors.bias, 0.0, 1e-12);
  ASSERT_TRUE(s.replicates.floor);
  EXPECT_NEAR(s.replicates.floor->floor_rmse, 0.1, 1e-12);
  const std::string table = errors_table({s});
  EXPECT_EQ(table.substr(0, table.find('\n')).rfind("model,n,rmse_kN_per_cm,", 0), 0u);
  EXPECT_EQ(table.substr(table.find('\n') + 1).rfind("mean,4,0.1000,0.1000,0.0000,", 0), 0u) << table;
}

}  // namespace
}  // namespace draftlab::study

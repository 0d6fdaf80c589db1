// draftlab::stats::against_replicates. Sources: the R values of
// tests/stats/reference/replicate_noise/replicate_noise.csv (make_replicate_noise.R beside it:
// ave() treatment means, pf() both tails), and the identity RMSE^2 = floor^2 + lack^2.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "draftlab/core/error.hpp"
#include "draftlab/stats/stats.hpp"
#include "reference_csv.hpp"

using namespace draftlab;
using namespace draftlab::stats;
using draftlab::testing::close;
using draftlab::testing::reference_path;
using draftlab::testing::ReferenceCsv;

namespace {

struct Runs {
  std::vector<double> measured, predicted;
  std::vector<std::string> treatment;
};

std::string key_of(const csv::Table& t, std::size_t r) {
  return t.rows[r][t.require_column("speed_kph")] + "|" + t.rows[r][t.require_column("rake_deg")] + "|" +
         t.rows[r][t.require_column("depth_cm")];
}

Runs read_runs(const std::string& path) {
  const csv::Table t = csv::read_file(path);
  Runs runs;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    runs.measured.push_back(t.number(r, t.require_column("measured_kN_per_cm")));
    runs.predicted.push_back(t.number(r, t.require_column("predicted_kN_per_cm")));
    runs.treatment.push_back(key_of(t, r));
  }
  return runs;
}

// Each treatment's mean of `values` plus shift, run by run (R's ave()).
std::vector<double> treatment_means(const Runs& runs, const std::vector<double>& values, double shift) {
  std::map<std::string, std::pair<double, int>> sums;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sums[runs.treatment[i]].first += values[i];
    ++sums[runs.treatment[i]].second;
  }
  std::vector<double> out;
  for (const auto& k : runs.treatment) out.push_back(sums[k].first / sums[k].second + shift);
  return out;
}

void expect_reference(const ReplicateNoise& r, const std::string& dataset) {
  const ReferenceCsv ref(reference_path("replicate_noise/replicate_noise.csv"));
  auto at = [&](const char* column) { return ref.at("dataset", dataset, column); };
  EXPECT_EQ(r.floor.runs, static_cast<std::size_t>(at("runs")));
  EXPECT_EQ(r.floor.treatments, static_cast<std::size_t>(at("treatments")));
  EXPECT_EQ(r.floor.df_within, static_cast<int>(at("df_within")));
  for (auto [got, column] : {std::pair{r.floor.within_sd, "within_sd"}, {r.floor.floor_rmse, "floor_rmse"},
                             {r.lack_rms, "lack_rms"}, {r.rmse, "rmse"}, {r.f, "f"}, {r.p_farther, "p_farther"},
                             {r.p_closer, "p_closer"}})
    EXPECT_TRUE(close(got, at(column), 1e-9)) << column << ": " << got << " against R " << at(column);
}

}  // namespace

// The thesis's EDEM column (one value per treatment, thesis Table 5.12's Block SS 0) against
// the measured runs: R gives floor 0.0960, lack 0.0262, P(F <= f) 6.2e-5.
TEST(ReplicateNoise, ThesisEdemColumnAgainstR) {
  const Runs runs = read_runs(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv");
  const ReplicateNoise r = against_replicates(runs.measured, runs.predicted, runs.treatment);
  expect_reference(r, "thesis_edem");
  EXPECT_NEAR(r.rmse * r.rmse, r.floor.floor_rmse * r.floor.floor_rmse + r.lack_rms * r.lack_rms, 1e-15);
  EXPECT_NEAR(r.p_closer + r.p_farther, 1.0, 1e-12);
}

// An unbalanced design (89 runs, some treatments with 3 runs), prediction its treatment means + 0.01.
TEST(ReplicateNoise, UnbalancedDesignAgainstR) {
  const Runs runs = read_runs(reference_path("datasets/unbalanced.csv"));
  const std::vector<double> predicted = treatment_means(runs, runs.predicted, 0.01);
  expect_reference(against_replicates(runs.measured, predicted, runs.treatment), "unbalanced_shifted_means");
}

// Predicting each treatment's measured mean leaves only the floor: lack 0, F 0, P(F <= 0) = 0.
TEST(ReplicateNoise, TheTreatmentMeansReachTheFloor) {
  const Runs runs = read_runs(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv");
  const ReplicateNoise r = against_replicates(runs.measured, treatment_means(runs, runs.measured, 0), runs.treatment);
  EXPECT_NEAR(r.lack_rms, 0.0, 1e-12);
  EXPECT_NEAR(r.rmse, r.floor.floor_rmse, 1e-12);
  EXPECT_NEAR(r.p_closer, 0.0, 1e-12);
  // The floor alone, without a prediction, is the same.
  const ReplicateFloor floor = replicate_floor(runs.measured, runs.treatment);
  EXPECT_DOUBLE_EQ(floor.floor_rmse, r.floor.floor_rmse);
  EXPECT_DOUBLE_EQ(floor.within_sd, r.floor.within_sd);
  EXPECT_EQ(replicate_noise_text(r).rfind("replicate_floor_rmse=0.0960 lack_of_fit_rms=0.0000 lack_of_fit_F=0 df=24,72", 0), 0u)
      << replicate_noise_text(r);
}

TEST(ReplicateNoise, RefusesWhatItCannotSplit) {
  const std::vector<std::string> two = {"a", "a", "b", "b"};
  // a prediction that differs within treatment a
  EXPECT_THROW(against_replicates({1, 2, 3, 4}, {1, 1.5, 3, 3}, two), InputError);
  // no replicated treatment
  EXPECT_THROW(against_replicates({1, 2}, {1, 2}, {"a", "b"}), InputError);
  // no scatter within the treatments
  EXPECT_THROW(against_replicates({1, 1, 3, 3}, {1, 1, 3, 3}, two), InputError);
  EXPECT_THROW(against_replicates({1, 2, 3}, {1, 1, 3, 3}, two), InputError);
  EXPECT_THROW(against_replicates({1, NAN, 3, 4}, {1, 1, 3, 3}, two), InputError);
  EXPECT_THROW(replicate_floor({1, 2}, {"a", "b"}), InputError);
}

// The report falls back to the floor alone when the prediction differs within a treatment, and
// to nothing without replicates, saying why.
TEST(ReplicateNoise, ReportFallsBackToTheFloorThenToNothing) {
  const Runs runs = read_runs(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv");
  std::vector<double> per_run = runs.predicted;
  per_run[0] += 0.01;
  const ReplicateReport r = replicate_report(runs.measured, per_run, runs.treatment);
  ASSERT_TRUE(r.floor);
  EXPECT_FALSE(r.split);
  EXPECT_NE(r.why.find("differs within treatment"), std::string::npos) << r.why;
  EXPECT_EQ(replicate_report_text(r), "replicate_floor_rmse=0.0960");
  const ReplicateReport none = replicate_report({1, 2}, {1, 2}, {"a", "b"});
  EXPECT_FALSE(none.floor);
  EXPECT_EQ(replicate_report_text(none), "");
  EXPECT_NE(none.why.find("no treatment has two runs"), std::string::npos) << none.why;
  const ReplicateReport both = replicate_report(runs.measured, runs.predicted, runs.treatment);
  ASSERT_TRUE(both.split);
  EXPECT_TRUE(both.why.empty());
}

// The run sheet of the thesis design (4.2.2): 4 rakes x 3 depths x 2 speeds x 4 blocks = 96
// runs, randomised separately per rake angle, after one dry run for rolling resistance (4.2.1).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "draftlab/core/error.hpp"
#include "draftlab/plan/plan.hpp"
#include "run_process.hpp"

using namespace draftlab;

TEST(Plan, ThesisDesignHas96RunsAfterARollingRun) {
  auto rows = plan::make_plan({}, 42);
  ASSERT_EQ(rows.size(), 97u);
  EXPECT_EQ(rows[0].kind, "rolling");
  std::set<std::tuple<double, int, double, double>> cells;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].run_order, static_cast<int>(i + 1));
    EXPECT_EQ(rows[i].width_cm, 5.0);
    cells.insert({rows[i].rake_deg, rows[i].block, rows[i].depth_cm, rows[i].speed_kph});
  }
  EXPECT_EQ(cells.size(), 96u);  // every rake x block x depth x speed once
}

TEST(Plan, EachRakeAngleIsRandomisedOnItsOwn) {
  auto rows = plan::make_plan({}, 42);
  const std::vector<double> rakes = {30, 45, 60, 75};
  int shuffled = 0;
  for (std::size_t r = 0; r < 4; ++r) {
    std::vector<plan::Row> group(rows.begin() + 1 + 24 * r, rows.begin() + 1 + 24 * (r + 1));
    for (const auto& row : group) EXPECT_EQ(row.rake_deg, rakes[r]);  // contiguous, in order
    bool in_generation_order = true;
    for (std::size_t i = 1; i < group.size(); ++i)
      in_generation_order = in_generation_order && std::tie(group[i - 1].block, group[i - 1].depth_cm) <=
                                                       std::tie(group[i].block, group[i].depth_cm);
    shuffled += !in_generation_order;
  }
  EXPECT_EQ(shuffled, 4);
}

TEST(Plan, TheSeedReproducesTheSheet) {
  auto a = plan::to_csv(plan::make_plan({}, 7));
  EXPECT_EQ(a, plan::to_csv(plan::make_plan({}, 7)));
  EXPECT_NE(a, plan::to_csv(plan::make_plan({}, 8)));
}

TEST(Plan, AnyFactorLevels) {
  plan::Levels l;
  l.rakes_deg = {20, 40};
  l.depths_cm = {10};
  l.speeds_kph = {2, 4, 6};
  l.blocks = 3;
  l.rolling_first = false;
  EXPECT_EQ(plan::make_plan(l, 1).size(), 2u * 1 * 3 * 3);
  l.blocks = 0;
  EXPECT_THROW(plan::make_plan(l, 1), InputError);
  l.blocks = 1;
  l.rakes_deg = {120};
  EXPECT_THROW(plan::make_plan(l, 1), InputError);
}

TEST(Plan, DrawIsUniformOverItsRange) {
  plan::Draw d(3);
  std::map<std::uint64_t, int> seen;
  for (int i = 0; i < 6000; ++i) ++seen[d.below(6)];
  ASSERT_EQ(seen.size(), 6u);
  // Each face 1000 expected; 5 standard deviations (sqrt(6000 * 1/6 * 5/6) = 28.9) either side.
  for (auto [face, n] : seen) EXPECT_NEAR(n, 1000, 145) << face;
}

TEST(PlanCommand, WritesTheSheetAndRefusesBadLevels) {
  const std::string out = std::string(DRAFTLAB_BINARY_DIR) + "/tests/plan/plan.csv";
  auto r = draftlab::testing::run_process(DRAFTLAB_EXE, {"plan", "--out", out, "--seed", "5"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), plan::to_csv(plan::make_plan({}, 5)));
  // Line 1 is the header, for R's read.csv and Excel; the seed is in the sidecar.
  EXPECT_EQ(ss.str().rfind("run_order,kind,block,speed_kph,rake_deg,depth_cm,width_cm\n", 0), 0u);
  std::ifstream meta(out + ".meta.json");
  std::stringstream ms;
  ms << meta.rdbuf();
  EXPECT_NE(ms.str().find("\"seed\": 5"), std::string::npos) << ms.str();
  auto bad = draftlab::testing::run_process(DRAFTLAB_EXE, {"plan", "--out", out, "--depths", "15,deep"});
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.err.find("--depths"), std::string::npos);
}

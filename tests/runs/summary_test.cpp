// From stored readings to specific draft as the thesis did it (5.3.1): median minus the
// rolling resistance, divided by the 5 cm tool width. Expected values are arithmetic on the
// readings each test stores.
#include <gtest/gtest.h>

#include <filesystem>

#include "scratch.hpp"
#include "draftlab/core/csv.hpp"
#include "draftlab/runs/summary.hpp"

using namespace draftlab;
namespace fs = std::filesystem;

namespace {

store::Store fresh(const std::string& name) {
  return store::Store::open(draftlab::testing::fresh_database("runs_summary", name).string());
}

store::Id add_run(store::Store& s, store::Id session, const std::string& kind, double at_s,
                  const std::vector<double>& kN, const std::string& mode = "gross") {
  store::RunInfo info;
  info.kind = kind;
  info.started_at_s = at_s;
  if (kind == "run") {
    info.block = 1;
    info.speed_kph = 3;
    info.rake_deg = 30;
    info.depth_cm = 15;
  }
  auto run = s.begin_run(session, info);
  double t = at_s;
  for (double v : kN) s.append_reading(run, t += 0.1, v, mode, "");
  s.end_run(run, t);
  return run;
}

}  // namespace

TEST(RunSummary, ThesisRollingRunGives107AndIsSubtracted) {
  auto s = fresh("thesis");
  auto session = s.begin_session("test", "", 0);
  auto t = csv::read_file(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_rolling_resistance_kN.csv");
  std::vector<double> rolling;
  for (std::size_t r = 0; r < t.rows.size(); ++r) rolling.push_back(t.number(r, 1));
  add_run(s, session, "rolling", 0, rolling);
  add_run(s, session, "run", 100, {3.0, 3.1, 3.2});
  s.commit();
  auto sums = runs::summarise(s);
  ASSERT_EQ(sums.size(), 2u);
  EXPECT_DOUBLE_EQ(*sums[0].median_kN, 1.07);  // thesis Table 5.2
  EXPECT_DOUBLE_EQ(*sums[1].rolling_kN, 1.07);
  EXPECT_DOUBLE_EQ(*sums[1].net_draft_kN, 3.1 - 1.07);
  EXPECT_DOUBLE_EQ(*sums[1].specific_draft_kN_per_cm, (3.1 - 1.07) / 5.0);
}

TEST(RunSummary, TakesTheRollingRunNearestInTime) {
  auto s = fresh("nearest");
  auto session = s.begin_session("test", "", 0);
  auto early = add_run(s, session, "rolling", 0, {1.0});
  auto late = add_run(s, session, "rolling", 1000, {2.0});
  add_run(s, session, "run", 300, {5.0});
  add_run(s, session, "run", 800, {5.0});
  add_run(s, session, "run", 500, {5.0});  // equally far: the earlier rolling run
  s.commit();
  auto sums = runs::summarise(s);
  EXPECT_EQ(sums[2].rolling_run, early);
  EXPECT_DOUBLE_EQ(*sums[2].net_draft_kN, 4.0);
  EXPECT_EQ(sums[3].rolling_run, late);
  EXPECT_DOUBLE_EQ(*sums[3].net_draft_kN, 3.0);
  EXPECT_EQ(sums[4].rolling_run, early);
}

TEST(RunSummary, AGivenRollingResistanceOverridesTheRollingRuns) {
  auto s = fresh("given");
  auto session = s.begin_session("test", "", 0);
  add_run(s, session, "rolling", 0, {1.0});
  add_run(s, session, "run", 10, {4.0, 4.5, 5.0});
  s.commit();
  runs::SummaryOptions o;
  o.rolling_kN = 1.07;
  auto sums = runs::summarise(s, o);
  EXPECT_FALSE(sums[1].rolling_run.has_value());
  EXPECT_DOUBLE_EQ(*sums[1].net_draft_kN, 4.5 - 1.07);
}

TEST(RunSummary, WithoutRollingResistanceThereIsNoDraft) {
  auto s = fresh("none");
  add_run(s, s.begin_session("test", "", 0), "run", 10, {4.0});
  s.commit();
  auto sums = runs::summarise(s);
  EXPECT_DOUBLE_EQ(*sums[0].median_kN, 4.0);
  EXPECT_FALSE(sums[0].net_draft_kN.has_value());
  EXPECT_FALSE(sums[0].specific_draft_kN_per_cm.has_value());
  EXPECT_NE(sums[0].problem.find("rolling"), std::string::npos);
}

TEST(RunSummary, NetModeReadingsNeedAGivenRollingResistance) {
  auto s = fresh("net");
  auto session = s.begin_session("test", "", 0);
  add_run(s, session, "rolling", 0, {1.0});
  add_run(s, session, "run", 10, {4.0}, "net");
  s.commit();
  EXPECT_FALSE(runs::summarise(s)[1].specific_draft_kN_per_cm.has_value());
  runs::SummaryOptions o;
  o.rolling_kN = 0.0;  // the display's tare already took the rolling resistance out
  EXPECT_DOUBLE_EQ(*runs::summarise(s, o)[1].specific_draft_kN_per_cm, 4.0 / 5.0);
}

TEST(RunSummary, FilterAndTrimmingAreOptions) {
  auto s = fresh("options");
  auto session = s.begin_session("test", "", 0);
  add_run(s, session, "rolling", 0, {1.0});
  // Ramp from the rolling level to 5 kN and back: untrimmed, the ramps pull the median down.
  std::vector<double> v = {1.0, 2.0, 3.0, 4.0};
  for (int i = 0; i < 6; ++i) v.push_back(5.0);
  v.push_back(5.0 + 40.0);  // one vibration spike
  for (double x : {4.0, 3.0, 2.0, 1.0}) v.push_back(x);
  add_run(s, session, "run", 10, v);
  s.commit();
  // Sorted: 1 1 2 2 3 3 4 4 5 5 5 5 5 5 45; the 8th of 15 is 4: the ramps pull the median down.
  auto plain = runs::summarise(s)[1];
  EXPECT_DOUBLE_EQ(*plain.median_kN, 4.0);
  runs::SummaryOptions trim;
  trim.trim_transients = true;
  auto trimmed = runs::summarise(s, trim)[1];
  // Baseline 1 (the rolling run), level 4: threshold 2.5. Smoothed over 5 readings (windows
  // shrink at the ends) index 0 gives median{1,2,3} = 2 and index 14 median{3,2,1} = 2, below;
  // indices 1 and 13 give 2.5. One reading is trimmed at each end; of the 13 left
  // (2 2 3 3 4 4 5 5 5 5 5 5 45) the median is 5, the steady level.
  EXPECT_EQ(trimmed.trimmed, 2u);
  EXPECT_DOUBLE_EQ(*trimmed.median_kN, 5.0);
  runs::SummaryOptions filter;
  filter.filter_window = 3;
  auto filtered = runs::summarise(s, filter)[1];
  // Window 3: 1.5 2 3 4 5 5 5 5 5 5 5 4 3 2 1.5 (the spike gone); the 8th of 15 sorted is 4.
  EXPECT_EQ(filtered.count, 15u);
  EXPECT_DOUBLE_EQ(*filtered.median_kN, 4.0);
}

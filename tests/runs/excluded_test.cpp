// The excluded state of a run (schema version 4): a store of version 3 opens with its data
// and every run included; an edit excludes a run with a reason, logged like any edit; the
// summaries leave excluded runs out unless asked, and an excluded rolling run is never
// subtracted. Expected drafts are arithmetic on the readings stored here (thesis 5.3.1:
// (median - rolling) / width).
#include <gtest/gtest.h>

#include <filesystem>

#include "scratch.hpp"
#include "draftlab/core/error.hpp"
#include "draftlab/runs/summary.hpp"

using namespace draftlab;
namespace fs = std::filesystem;

namespace {

std::string fresh_path(const std::string& name) { return draftlab::testing::fresh_database("runs_excluded", name).string(); }

store::Id add_run(store::Store& s, store::Id session, const std::string& kind, double at_s,
                  const std::vector<double>& kN) {
  store::RunInfo info;
  info.kind = kind;
  info.started_at_s = at_s;
  if (kind == "run") {
    info.block = 1;
    info.speed_kph = 3;
    info.rake_deg = 45;
    info.depth_cm = 25;
  }
  const auto run = s.begin_run(session, info);
  for (std::size_t i = 0; i < kN.size(); ++i) s.append_reading(run, at_s + 0.1 * static_cast<double>(i), kN[i], "gross", "x");
  s.end_run(run, at_s + 10);
  s.commit();
  return run;
}

}  // namespace

TEST(ExcludedRuns, AVersion3StoreOpensWithItsDataAndEveryRunIncluded) {
  const auto path = fresh_path("v3");
  {
    auto old = store::Store::create_at_version(path, 3);
    const auto session = old.begin_session("old", "", 0);
    add_run(old, session, "rolling", 100, {1.0});
    add_run(old, session, "run", 200, {3.5, 3.5});
    EXPECT_EQ(old.schema_version(), 3);
  }
  auto s = store::Store::open(path);
  EXPECT_EQ(s.schema_version(), 4);
  const auto runs = s.runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_FALSE(runs[0].excluded);
  EXPECT_FALSE(runs[1].excluded);
  EXPECT_EQ(s.readings(runs[1].id).size(), 2u);
  const auto sums = runs::summarise(s);
  ASSERT_EQ(sums.size(), 2u);
  EXPECT_DOUBLE_EQ(*sums[1].specific_draft_kN_per_cm, (3.5 - 1.0) / 5.0);
}

TEST(ExcludedRuns, AnEditExcludesWithAReasonAndIncludesAgainBothLogged) {
  auto s = store::Store::open(fresh_path("edit"));
  const auto session = s.begin_session("test", "", 0);
  const auto run = add_run(s, session, "run", 200, {3.0});
  s.edit_run(run, "excluded", "yes", "tine hit a stone", 300);
  EXPECT_TRUE(s.runs()[0].excluded);
  EXPECT_EQ(s.runs()[0].excluded_reason, "tine hit a stone");
  s.edit_run(run, "excluded", "no", "the stone was after the run", 301);
  EXPECT_FALSE(s.runs()[0].excluded);
  EXPECT_EQ(s.runs()[0].excluded_reason, "");
  const auto edits = s.edits();
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_EQ(edits[0].field, "excluded");
  EXPECT_EQ(edits[0].old_value, "0");
  EXPECT_EQ(edits[0].new_value, "1");
  EXPECT_EQ(edits[1].old_value, "1");
  EXPECT_THROW(s.edit_run(run, "excluded", "perhaps", "x", 302), InputError);
  EXPECT_THROW(s.set_excluded(run, true, "", 302), InputError);
  EXPECT_EQ(s.edits().size(), 2u);
}

// Rolling 1.0 kN at t=100 (excluded: the tine dragged), 1.5 kN at t=1000; the run at t=200 is
// nearest the first, but with it excluded the second is subtracted: (4.0 - 1.5) / 5 = 0.5.
TEST(ExcludedRuns, SummariesLeaveExcludedRunsOutUnlessAskedAndNeverSubtractAnExcludedRollingRun) {
  auto s = store::Store::open(fresh_path("summary"));
  const auto session = s.begin_session("test", "", 0);
  const auto rolling = add_run(s, session, "rolling", 100, {1.0});
  add_run(s, session, "rolling", 1000, {1.5});
  add_run(s, session, "run", 200, {4.0});
  const auto redone = add_run(s, session, "run", 300, {9.0});
  s.set_excluded(rolling, true, "tine dragged", 400);
  s.set_excluded(redone, true, "redone by the operator", 400);
  const auto used = runs::summarise(s);
  ASSERT_EQ(used.size(), 2u);
  EXPECT_DOUBLE_EQ(*used[1].specific_draft_kN_per_cm, (4.0 - 1.5) / 5.0);
  runs::SummaryOptions all;
  all.include_excluded = true;
  const auto every = runs::summarise(s, all);
  ASSERT_EQ(every.size(), 4u);
  EXPECT_DOUBLE_EQ(*every[2].specific_draft_kN_per_cm, (4.0 - 1.0) / 5.0);
  EXPECT_EQ(*runs::rolling_for(s, {}, 200).run, s.runs()[1].id);
}

// Flagged, not dropped: a frozen stretch's repeats count unless --drop-frozen. Readings 2.0,
// then 5.0 eight times (the stale value, flagged frozen from t=200.1 to its end at 201.0), then
// 2.2: kept, the median is 5.0; dropped (the first 5.0 kept), the median of 2.0, 5.0, 2.2 is 2.2.
TEST(ExcludedRuns, FrozenRepeatsStayInTheSummaryUnlessDropFrozenIsAsked) {
  auto s = store::Store::open(fresh_path("frozen"));
  const auto session = s.begin_session("test", "", 0);
  const auto run = add_run(s, session, "run", 200, {2.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 2.2});
  s.append_event(run, 200.6, "frozen", "", "", "", 6, 0.5);
  s.append_event(run, 200.9, "frozen_end", "", "", "", 8, 0.8);
  s.commit();
  runs::SummaryOptions o;
  o.rolling_kN = 0.0;
  auto kept = runs::summarise(s, o);
  EXPECT_DOUBLE_EQ(*kept[0].median_kN, 5.0);
  EXPECT_EQ(kept[0].frozen_events, 1u);
  EXPECT_EQ(kept[0].frozen_dropped, 0u);
  o.drop_frozen = true;
  auto dropped = runs::summarise(s, o);
  EXPECT_DOUBLE_EQ(*dropped[0].median_kN, 2.2);
  EXPECT_EQ(dropped[0].frozen_dropped, 7u);
  EXPECT_EQ(dropped[0].count, 3u);
}

// The field session without a port, a terminal or Qt: bytes and operator commands in, the
// store and the operator's screen out. Lines are MSI string-1 ("%7.2f kN GROSS\r\n",
// msi-protocol.md 2.1); the first line after the stream starts is dropped as a possible fragment.
#include "scratch.hpp"
#include "draftlab/serial/field_session.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "draftlab/runs/summary.hpp"

using namespace draftlab;
using namespace draftlab::serial;
namespace fs = std::filesystem;

namespace {

fs::path fresh_db(const std::string& tag) { return draftlab::testing::fresh_database("field_session", tag); }

SessionRun rolling_run() {
  plan::PlannedRun p;
  p.kind = "rolling";
  p.run_order = "1";
  return session_run(p);
}

SessionRun draft_run(int block, double speed, double rake, double depth, const std::string& order) {
  plan::PlannedRun p;
  Treatment t;
  t.block = block;
  t.speed_kph = speed;
  t.rake_deg = rake;
  t.depth_cm = depth;
  p.treatment = t;
  p.run_order = order;
  return session_run(p);
}

struct Screen {
  std::vector<std::string> said, warned;
  FieldOutput output() {
    return {[this](const std::string& s) { said.push_back(s); }, [this](const std::string& s) { warned.push_back(s); }};
  }
  std::string all() const {
    std::string out;
    for (const auto& s : said) out += s + "\n";
    return out;
  }
};

// A field day's clock: every call moves on by 100 ms (the MSI's 10 Hz).
struct Clock {
  SystemTime t = std::chrono::system_clock::now();
  SystemTime tick() { return t += std::chrono::milliseconds(100); }
};

void send(FieldSession& s, Clock& clock, const std::vector<double>& kN, const char* mode = "GROSS") {
  for (double v : kN) {
    char line[40];
    std::snprintf(line, sizeof line, "%7.2f kN %s\r\n", v, mode);
    s.feed(reinterpret_cast<const std::uint8_t*>(line), std::strlen(line), clock.tick());
  }
}

FieldSessionConfig sheet_config(std::vector<SessionRun> runs) {
  FieldSessionConfig c;
  c.runs = std::move(runs);
  c.walking = true;
  c.session_source = "test";
  c.format_name = "string1";
  c.run_source = "/dev/test";
  return c;
}

// The first two runs of `sheet` logged, then the laptop's battery: the session closes on SIGHUP.
void log_two_runs_then_hang_up(const fs::path& db, const std::vector<SessionRun>& sheet, Clock& clock) {
  auto store = store::Store::open(db.string());
  Screen screen;
  FieldSession s(store, sheet_config(sheet), msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  s.command("next", clock.tick());
  s.command("next", clock.tick());
  s.close("SIGHUP", clock.tick());
}

}  // namespace

// The live figure is runs::summarise's: (median - rolling median) / width, thesis 5.3.1. Rolling
// run 1.0, 1.1, 1.2 -> 1.1 kN; draft run 4.0 ... 4.4 -> median 4.2, net 3.1 kN, 0.62 kN/cm on
// the 5 cm tine; against a predicted 0.5 kN/cm the difference is +0.12 kN/cm (+24 %).
TEST(FieldSession, LiveNetDraftIsTheOneRunsComputesAgainstThePredictionInKNPerCm) {
  const auto db = fresh_db("net");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  auto config = sheet_config({rolling_run(), draft_run(1, 3, 45, 25, "2")});
  config.predict = [](const Treatment&) { return std::optional<double>(0.5); };
  FieldSession s(store, config, msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  send(s, clock, {0.0});  // the fragment the parser drops
  s.command("next", clock.tick());
  send(s, clock, {1.0, 1.2, 1.1});
  s.command("next", clock.tick());
  send(s, clock, {4.0, 4.4, 4.2, 4.1, 4.3});
  const auto status = s.status(clock.tick());
  EXPECT_NE(status.second.find("net 0.620 kN/cm pred 0.500 +24%"), std::string::npos) << status.second;
  s.command("stop", clock.tick());
  EXPECT_NE(screen.all().find("median 4.200 kN"), std::string::npos) << screen.all();
  EXPECT_NE(screen.all().find("net 3.100 kN = 0.620 kN/cm, predicted 0.500 kN/cm, difference +0.120 kN/cm (+24.0 %)"),
            std::string::npos)
      << screen.all();
  const auto sums = runs::summarise(store);
  ASSERT_EQ(sums.size(), 2u);
  EXPECT_DOUBLE_EQ(*sums[1].specific_draft_kN_per_cm, 0.62);
  fs::remove(db);
}

// --rolling-kN replaces the rolling run, as in `runs --rolling-kN`; a NET reading is then fine.
TEST(FieldSession, AGivenRollingResistanceIsSubtracted) {
  const auto db = fresh_db("given");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  FieldSessionConfig config;
  config.runs = {draft_run(1, 3, 45, 25, "1")};
  config.rolling_kN = 0.5;
  config.format_name = "string1";
  FieldSession s(store, config, msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  send(s, clock, {0.0, 3.0, 3.0, 3.0}, "NET  ");
  s.close("duration reached", clock.tick());
  // (3.0 - 0.5) / 5 = 0.5 kN/cm
  EXPECT_NE(screen.all().find("net 2.500 kN = 0.500 kN/cm"), std::string::npos) << screen.all();
  fs::remove(db);
}

TEST(FieldSession, WithoutARollingRunTheScreenSaysWhyThereIsNoNetDraft) {
  const auto db = fresh_db("norolling");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  FieldSession s(store, sheet_config({draft_run(1, 3, 45, 25, "1")}), msi::make_format("string1"), screen.output(),
                 clock.tick());
  s.start(clock.tick());
  s.command("next", clock.tick());
  send(s, clock, {0.0, 3.0, 3.1});
  EXPECT_NE(s.status(clock.tick()).second.find("net - kN/cm"), std::string::npos);
  s.command("stop", clock.tick());
  EXPECT_NE(screen.all().find("no net draft: no rolling run to subtract"), std::string::npos) << screen.all();
  fs::remove(db);
}

TEST(FieldSession, AnEmptyEnterStartsNothing) {
  const auto db = fresh_db("enter");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  FieldSession s(store, sheet_config({draft_run(1, 3, 45, 25, "1")}), msi::make_format("string1"), screen.output(),
                 clock.tick());
  s.start(clock.tick());
  s.command("", clock.tick());
  EXPECT_FALSE(s.in_run());
  EXPECT_TRUE(store.runs().empty());
  fs::remove(db);
}

// redo during a run and redo after it: each time the earlier run is excluded with its reason,
// and the summaries leave it out unless asked.
TEST(FieldSession, RedoExcludesTheEarlierRunAndSummariesLeaveItOut) {
  const auto db = fresh_db("redo");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  FieldSession s(store, sheet_config({draft_run(1, 3, 45, 25, "1"), draft_run(1, 5, 45, 25, "2")}),
                 msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  send(s, clock, {0.0});
  s.command("next", clock.tick());  // run 1
  send(s, clock, {9.0, 9.0});
  s.command("redo", clock.tick());  // during: run 1 excluded, run 2 logs the same treatment
  send(s, clock, {3.0, 3.0});
  s.command("stop", clock.tick());
  s.command("redo", clock.tick());  // after: run 2 excluded, run 3
  send(s, clock, {3.5, 3.5});
  s.command("next", clock.tick());  // run 3 done, run 4 (planned 2)
  s.command("quit", clock.tick());
  const auto runs = store.runs();
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_TRUE(runs[0].excluded);
  EXPECT_EQ(runs[0].excluded_reason, "redone by the operator");
  EXPECT_TRUE(runs[1].excluded);
  EXPECT_FALSE(runs[2].excluded);
  EXPECT_FALSE(runs[3].excluded);
  EXPECT_NE(screen.all().find("run 1 excluded: redone by the operator"), std::string::npos) << screen.all();
  runs::SummaryOptions o;
  o.rolling_kN = 0.0;
  const auto used = runs::summarise(store, o);
  ASSERT_EQ(used.size(), 2u);
  EXPECT_EQ(used[0].run.id, runs[2].id);
  o.include_excluded = true;
  EXPECT_EQ(runs::summarise(store, o).size(), 4u);
  fs::remove(db);
}

// A sheet partly in the store (runs 1 and 2 of 3 logged, then the laptop's battery): the next
// session on it starts at run 3 and says so.
TEST(FieldSession, AHalfDoneSheetResumesAtTheFirstRunNotLogged) {
  const auto db = fresh_db("resume");
  const std::vector<SessionRun> sheet = {rolling_run(), draft_run(1, 3, 45, 25, "2"), draft_run(1, 5, 45, 25, "3")};
  Clock clock;
  log_two_runs_then_hang_up(db, sheet, clock);
  auto store = store::Store::open(db.string());
  Screen screen;
  FieldSession s(store, sheet_config(sheet), msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  EXPECT_NE(screen.all().find("2 of 3 planned runs are already in the store; starting at 3/3"), std::string::npos)
      << screen.all();
  EXPECT_NE(screen.all().find("next: 3/3"), std::string::npos) << screen.all();
  s.command("next", clock.tick());
  s.command("next", clock.tick());  // the sheet is done
  EXPECT_TRUE(s.finished());
  const auto runs = store.runs();
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[2].info.speed_kph, 5.0);
  EXPECT_EQ(runs[2].info.extras.at(0).second, "3");
  fs::remove(db);
}

// A note goes to the run on screen (the one logged, else the last one), and the screen says which.
TEST(FieldSession, NotesGoToTheRunOnScreenAreAcknowledgedAndReachTheSummary) {
  const auto db = fresh_db("notes");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  FieldSession s(store, sheet_config({draft_run(1, 3, 45, 25, "1"), draft_run(1, 5, 45, 25, "2")}),
                 msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  s.command("next", clock.tick());
  s.command("note stone at 30 m", clock.tick());
  s.command("stop", clock.tick());
  s.command("note wet patch", clock.tick());
  const auto run = store.runs().at(0).id;
  EXPECT_NE(screen.all().find("note stored on run " + std::to_string(run) + " (1/2): stone at 30 m"), std::string::npos)
      << screen.all();
  EXPECT_NE(screen.all().find("note stored on run " + std::to_string(run) + " (1/2): wet patch"), std::string::npos);
  runs::SummaryOptions o;
  o.rolling_kN = 0.0;
  const auto sums = runs::summarise(store, o);
  ASSERT_EQ(sums.size(), 1u);
  EXPECT_EQ(sums[0].notes, (std::vector<std::string>{"stone at 30 m", "wet patch"}));
  fs::remove(db);
}

// Two lines of at most 80 columns, the worst case filled: a long treatment, every counter,
// the device gone; the first line carries the treatment, elapsed time and the countdown.
TEST(FieldSession, StatusFitsEightyColumnsAndBetweenRunsShowsNoFiguresAsCurrent) {
  const auto db = fresh_db("status");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  auto config = sheet_config({draft_run(12, 12.5, 37.5, 112.5, "101"), draft_run(3, 5, 45, 25, "102")});
  config.duration_s = 3600;
  config.rolling_kN = 1.25;
  config.predict = [](const Treatment&) { return std::optional<double>(-10.125); };
  config.runs[0].treatment->width_cm = 12.5;
  config.runs[0].info.width_cm = 12.5;
  FieldSession s(store, config, msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  s.command("next", clock.tick());
  send(s, clock, {0.0, -999.99, 9999.99, -999.99});
  const SteadyTime now{};
  for (auto kind : {EventKind::dropout, EventKind::frozen, EventKind::garbage_burst, EventKind::device_vanished})
    s.record({kind, now, now, 0, ""}, clock.tick(), clock.t);
  s.feed(reinterpret_cast<const std::uint8_t*>("garbage\r\n"), 9, clock.tick());
  const auto during = s.status(clock.tick());
  EXPECT_LE(during.first.size(), kStatusColumns) << during.first;
  EXPECT_LE(during.second.size(), kStatusColumns) << during.second;
  EXPECT_NE(during.first.find("b12 12.5km/h rake37.5 d112.5cm w12.5cm"), std::string::npos) << during.first;
  EXPECT_NE(during.first.find("| 00:0"), std::string::npos) << during.first;  // under ten seconds in
  EXPECT_NE(during.first.find("stops in 59:5"), std::string::npos) << during.first;
  EXPECT_NE(during.second.find("DEVICE GONE"), std::string::npos) << during.second;
  s.command("stop", clock.tick());
  const auto between = s.status(clock.tick());
  EXPECT_LE(between.first.size(), kStatusColumns);
  EXPECT_LE(between.second.size(), kStatusColumns);
  EXPECT_NE(between.first.find("between runs"), std::string::npos) << between.first;
  EXPECT_NE(between.first.find("next 2/2"), std::string::npos) << between.first;
  EXPECT_EQ(between.second.find("med"), std::string::npos) << between.second;
  EXPECT_EQ(between.second.find("net"), std::string::npos) << between.second;
  EXPECT_EQ(between.second.find(" n "), std::string::npos) << between.second;
  fs::remove(db);
}

// Between runs nothing is stored, but a bad link is said (through the session's own output, so
// the terminal's status is cleared first).
TEST(FieldSession, AnEventBetweenRunsIsSaidAndNotStored) {
  const auto db = fresh_db("between");
  auto store = store::Store::open(db.string());
  Screen screen;
  Clock clock;
  FieldSession s(store, sheet_config({draft_run(1, 3, 45, 25, "1")}), msi::make_format("string1"), screen.output(),
                 clock.tick());
  s.start(clock.tick());
  const SteadyTime now{};
  s.record({EventKind::dropout, now, now, 0, "no line for 0.600 s"}, clock.tick(), clock.t);
  ASSERT_EQ(screen.warned.size(), 1u);
  EXPECT_EQ(screen.warned[0], "between runs: dropout: no line for 0.600 s");
  EXPECT_TRUE(store.runs().empty());
  fs::remove(db);
}

// The laptop died right after a bad run: after the resume, `redo` and `note` refer to the last
// stored run, as they would have before.
TEST(FieldSession, AfterAResumeRedoAndNoteReferToTheLastStoredRun) {
  const auto db = fresh_db("resumeredo");
  const std::vector<SessionRun> sheet = {rolling_run(), draft_run(1, 3, 45, 25, "2"), draft_run(1, 5, 45, 25, "3")};
  Clock clock;
  log_two_runs_then_hang_up(db, sheet, clock);
  auto store = store::Store::open(db.string());
  Screen screen;
  FieldSession s(store, sheet_config(sheet), msi::make_format("string1"), screen.output(), clock.tick());
  s.start(clock.tick());
  s.command("note stone under the tine", clock.tick());
  s.command("redo", clock.tick());
  EXPECT_NE(screen.all().find("note stored on run 2 (2/3): stone under the tine"), std::string::npos) << screen.all();
  EXPECT_NE(screen.all().find("run 2 excluded: redone by the operator"), std::string::npos) << screen.all();
  EXPECT_NE(screen.all().find("run 3: logging 2/3"), std::string::npos) << screen.all();
  s.command("quit", clock.tick());
  const auto runs = store.runs();
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_TRUE(runs[1].excluded);
  EXPECT_EQ(runs[2].info.speed_kph, 3.0);
  fs::remove(db);
}

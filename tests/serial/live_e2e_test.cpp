// msi-sim --pty -> draftlab log -> draftlab export --readings, end to end through the
// binaries. The simulator writes the truth of every line it sent, with the time it sent it;
// every stored reading is checked against that truth. Rates are high (100 lines/s at 115200
// baud) so a second of streaming gives a hundred readings.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>
#include <filesystem>
#include <random>

#include "draftlab/store/store.hpp"
#include "draftlab/core/time.hpp"
#include "live_support.hpp"
#include "run_process.hpp"

using namespace draftlab::testing;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

// One run at 100 Hz; the truth profile's numbers are arbitrary but noisy (a real draft
// signal always has noise, msi-protocol.md 4.2), so no two neighbouring lines repeat for long.
std::string profile(double duration_s, const std::string& faults = "{}") {
  return R"({"rate_hz": 100, "format": "string1", "unit": "kN", "decimals": 2, "seed": 11,
             "faults": )" + faults + R"(,
             "runs": [{"block": 1, "speed_kph": 3, "rake_deg": 45, "depth_cm": 25, "duration_s": )" +
         std::to_string(duration_s) + R"(,
                       "truth": {"steady_kN": 4.2, "noise_sd_kN": 0.3}}]})";
}

std::vector<std::string> log_args(const fs::path& dir, double duration_s, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"log",       "--db",       (dir / "field.db").string(),
                                   "--port",    (dir / "usb-MSI_8000-if00").string(),
                                   "--block",   "1",          "--speed-kph", "3", "--rake-deg", "45", "--depth-cm", "25",
                                   "--baud",    "115200",     "--status",    "never",
                                   "--duration", std::to_string(duration_s)};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

long count_kind(const std::vector<draftlab::store::EventRow>& events, const std::string& kind) {
  long n = 0;
  for (const auto& e : events) n += e.kind == kind;
  return n;
}

std::string integrity(const fs::path& db) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) return "cannot open";
  std::string result;
  sqlite3_exec(
      h, "PRAGMA integrity_check",
      [](void* out, int, char** values, char**) {
        *static_cast<std::string*>(out) += values[0] ? values[0] : "";
        return 0;
      },
      &result, nullptr);
  sqlite3_close(h);
  return result;
}

}  // namespace

TEST(LiveLogging, EveryStoredReadingIsALineTheSimulatorSentInOrderWithoutGaps) {
  const fs::path dir = fresh_scratch_dir("live_clean");
  auto sim = start_sim(dir, profile(4.0));
  // A prediction of 0.8 kN/cm for this treatment.
  const std::string predicted = write_file(dir / "predicted.csv",
                                           "speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n"
                                           "3,45,25,0.8\n5,45,25,0.9\n");
  // The live comparison is net of the rolling resistance, in kN/cm, as `runs` computes it.
  const auto r = run_process(DRAFTLAB_EXE, log_args(dir, 2.0, {"--predicted", predicted, "--rolling-kN", "0.2"}));
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("duration reached"), std::string::npos) << r.out;
  const auto readings = export_readings(dir / "field.db");
  // The summary's median and difference are those of the stored readings against 4.0 kN.
  std::vector<double> kN;
  for (const auto& x : readings) kN.push_back(x.kN);
  std::sort(kN.begin(), kN.end());
  const double median = kN.size() % 2 ? kN[kN.size() / 2] : (kN[kN.size() / 2 - 1] + kN[kN.size() / 2]) / 2;
  char expected[160];
  std::snprintf(expected, sizeof expected, "median %.3f kN", median);
  EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
  const double specific = (median - 0.2) / 5.0;
  std::snprintf(expected, sizeof expected, "net %.3f kN = %.3f kN/cm, predicted 0.800 kN/cm, difference %+.3f kN/cm",
                median - 0.2, specific, specific - 0.8);
  EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
  const auto lines = valid_lines(read_truth(dir / "truth.csv"));
  // 2 s at 100 lines/s is 200 lines; the first after the open is dropped as a possible
  // fragment, and start-up takes a little of the 2 s: at least 150.
  ASSERT_GE(readings.size(), 150u);
  EXPECT_LE(readings.size(), 200u);
  for (std::size_t i = 0; i < readings.size(); ++i) EXPECT_EQ(readings[i].sequence, static_cast<long>(i + 1));
  EXPECT_TRUE(align(readings, lines).has_value()) << "stored readings are not a gap-free run of the truth";
  fs::remove_all(dir);
}

TEST(LiveLogging, SilenceFrozenValueAndGarbageAreEachDetectedAndStored) {
  const fs::path dir = fresh_scratch_dir("live_faults");
  // Silence 1.5-2.1 s, the last value repeated 2.6-3.6 s, garbage lines at 6 per second; the
  // stream outlasts the 4 s of logging even when the logger is slow to start.
  auto sim = start_sim(
      dir, profile(6.0, R"({"garbage_rate_hz": 6, "silence": [{"at_s": 1.5, "duration_s": 0.6}],
                            "frozen": [{"at_s": 2.6, "duration_s": 1.0}]})"));
  const auto r = run_process(DRAFTLAB_EXE, log_args(dir, 4.0, {"--frozen-s", "0.5", "--dropout-factor", "25"}));
  ASSERT_EQ(r.exit_status, 0) << r.err;
  auto store = draftlab::store::Store::open_existing((dir / "field.db").string());
  const auto runs = store.runs();
  ASSERT_EQ(runs.size(), 1u);
  const auto events = store.events(runs[0].id);
  // 0.6 s of silence against a 250 ms threshold (25 x the learned 10 ms): one dropout, whose
  // end event gives the gap. (A loaded test machine may stall a process for a moment; such
  // shorter dropouts are real silences too, so only the long one is counted.)
  long long_gaps = 0;
  for (const auto& e : events) {
    double gap_s = 0;
    if (e.kind == "dropout_end" && std::sscanf(e.detail.c_str(), "line again after %lf s", &gap_s) == 1) {
      if (gap_s >= 0.5) {
        ++long_gaps;
        EXPECT_LE(gap_s, 1.0) << e.detail;  // 0.6 s of silence plus a line interval, and slack for a loaded machine
      }
    }
  }
  EXPECT_EQ(long_gaps, 1);
  EXPECT_EQ(count_kind(events, "dropout"), count_kind(events, "dropout_end"));
  // 1 s of one repeated value against --frozen-s 0.5: one frozen event, ended when it moves.
  EXPECT_EQ(count_kind(events, "frozen"), 1);
  EXPECT_EQ(count_kind(events, "frozen_end"), 1);
  // 6 garbage lines a second make 3 within 1 s (the default burst) within the run.
  EXPECT_GE(count_kind(events, "garbage_burst"), 1);
  // Every garbage line sent while logging is a rejected-line event, and none became a reading.
  const auto truth = read_truth(dir / "truth.csv");
  const auto readings = export_readings(dir / "field.db");
  ASSERT_FALSE(readings.empty());
  long garbage_sent = 0;
  for (const auto& t : truth)
    garbage_sent += t.kind == "garbage" && t.sent_at_s > readings.front().received_at_s &&
                    t.sent_at_s < readings.back().received_at_s;
  long rejected = 0;
  for (const auto& e : events) rejected += e.kind == "rejected" && e.reason != "first_line";
  EXPECT_GE(garbage_sent, 5);  // 6 per second over about 4 s: about 24 expected
  EXPECT_NEAR(rejected, garbage_sent, 2);  // the ends of the window may cut one either side
  EXPECT_TRUE(align(readings, valid_lines(truth)).has_value());
  fs::remove_all(dir);
}

TEST(LiveLogging, DeviceVanishingAndComingBackResumesTheSameRunWithTheGapAsEvents) {
  const fs::path dir = fresh_scratch_dir("live_vanish");
  auto sim = start_sim(dir, profile(4.0), {"--vanish-at", "1.0", "--vanish-for", "0.8"});
  const auto r = run_process(DRAFTLAB_EXE, log_args(dir, 3.0));
  ASSERT_EQ(r.exit_status, 0) << r.err;
  auto store = draftlab::store::Store::open_existing((dir / "field.db").string());
  ASSERT_EQ(store.runs().size(), 1u);  // one run, before and after the gap
  const auto events = store.events(store.runs()[0].id);
  EXPECT_EQ(count_kind(events, "device_vanished"), 1);
  EXPECT_EQ(count_kind(events, "device_back"), 1);
  const auto readings = export_readings(dir / "field.db");
  // Split at the gap; each side is a gap-free run of what was sent.
  std::size_t cut = 0;
  for (std::size_t i = 1; i < readings.size(); ++i)
    if (readings[i].received_at_s - readings[i - 1].received_at_s > 0.5) cut = i;
  ASSERT_GT(cut, 0u) << "no gap in the readings";
  const std::vector<StoredReading> before(readings.begin(), readings.begin() + static_cast<long>(cut));
  const std::vector<StoredReading> after(readings.begin() + static_cast<long>(cut), readings.end());
  // 0.8 s gone; back-off (100 ms doubling, capped at 2 s) adds at most one further step.
  const double gap_s = after.front().received_at_s - before.back().received_at_s;
  EXPECT_GE(gap_s, 0.75);
  EXPECT_LE(gap_s, 2.5);
  ASSERT_GE(after.size(), 50u);
  const auto lines = valid_lines(read_truth(dir / "truth.csv"));
  EXPECT_TRUE(align(before, lines).has_value());
  EXPECT_TRUE(align(after, lines).has_value());
  fs::remove_all(dir);
}

// SIGINT (Ctrl-C), SIGTERM (a shutdown) and SIGHUP (a closed terminal, a dropped SSH session)
// each end the run cleanly: before, SIGHUP killed the logger and left its run open.
class LiveLoggingSignal : public ::testing::TestWithParam<int> {};

TEST_P(LiveLoggingSignal, EndsTheRunCleanlyAndCheckpoints) {
  const int signo = GetParam();
  const std::string name = signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : "SIGHUP";
  const fs::path dir = fresh_scratch_dir("live_signal-" + name);
  auto sim = start_sim(dir, profile(4.0));
  std::vector<std::string> args = log_args(dir, 30.0);
  Child logger(DRAFTLAB_EXE, args);
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "field.db"); }, 10s));
  std::this_thread::sleep_for(700ms);
  logger.signal(signo);
  ASSERT_EQ(logger.wait(10s), 0) << logger.err();
  EXPECT_NE(logger.out().find("(" + name + ")"), std::string::npos) << logger.out();
  // The last connection's close checkpoints the WAL into the database and removes it.
  EXPECT_FALSE(fs::exists(dir / "field.db-wal"));
  auto store = draftlab::store::Store::open_existing((dir / "field.db").string());
  ASSERT_EQ(store.runs().size(), 1u);
  EXPECT_TRUE(store.runs()[0].ended_at_s.has_value());
  EXPECT_GE(export_readings(dir / "field.db").size(), 30u);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, LiveLoggingSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(param.param == SIGINT    ? "Sigint"
                                              : param.param == SIGTERM ? "Sigterm"
                                                                       : "Sighup");
                         });

// Before: with its folder deleted the logger went on into the deleted file, printed a normal
// summary, exited 0, and every reading was gone.
TEST(LiveLogging, AStoreFolderDeletedWhileLoggingIsRescuedAndNeverReportedAsSuccess) {
  const fs::path dir = fresh_scratch_dir("live_lost");
  auto sim = start_sim(dir, profile(6.0));
  const fs::path folder = dir / "campaign";
  fs::create_directories(folder);
  const fs::path rescue_folder = dir / "tmp";
  fs::create_directories(rescue_folder);
  std::vector<std::string> args = log_args(dir, 30.0);
  args[2] = (folder / "field.db").string();
  // The logger's working folder is the deleted one, as when the user cd'd into it: the rescue
  // goes to $TMPDIR.
  const fs::path cwd = fs::current_path();
  fs::current_path(folder);
  ::setenv("TMPDIR", rescue_folder.c_str(), 1);
  Child logger(DRAFTLAB_EXE, args);
  ::unsetenv("TMPDIR");
  fs::current_path(cwd);
  ASSERT_TRUE(wait_until([&] { return fs::exists(folder / "field.db"); }, 10s));
  std::this_thread::sleep_for(1000ms);
  fs::remove_all(folder);
  const int status = logger.wait(10s);
  EXPECT_EQ(status, 1) << logger.err();
  const std::string err = logger.err();
  EXPECT_NE(err.find("folder"), std::string::npos) << err;
  const auto at = err.find("rescued to ");
  ASSERT_NE(at, std::string::npos) << err;
  const std::string rescued = err.substr(at + 11, err.find(",", at) - at - 11);
  EXPECT_EQ(fs::path(rescued).parent_path(), rescue_folder) << rescued;
  auto store = draftlab::store::Store::open_read_only(rescued);
  ASSERT_EQ(store.runs().size(), 1u);
  EXPECT_TRUE(store.runs()[0].ended_at_s.has_value());
  // About 1 s at 100 lines/s before the folder went, and what came until the next commit.
  const auto readings = export_readings(rescued);
  EXPECT_GE(readings.size(), 60u);
  EXPECT_TRUE(align(readings, valid_lines(read_truth(dir / "truth.csv"))).has_value());
  fs::remove_all(dir);
}

// One writer at a time: a second logger (or a replay) is refused at once naming the first;
// readers work beside it, and the first logger's run is untouched.
TEST(LiveLogging, ASecondWriterIsRefusedNamingTheLoggerWhileReadersRead) {
  const fs::path dir = fresh_scratch_dir("live_second");
  auto sim = start_sim(dir, profile(6.0));
  Child first(DRAFTLAB_EXE, log_args(dir, 2.5));
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "field.db"); }, 10s));
  // A replay of a capture into the store being logged.
  const auto capture = run_process(DRAFTLAB_MSI_SIM, {"--profile", (dir / "profile.json").string(), "--out",
                                                      (dir / "capture").string()});
  ASSERT_EQ(capture.exit_status, 0) << capture.err;
  const auto second = run_process(DRAFTLAB_EXE, {"replay", "--db", (dir / "field.db").string(), "--manifest",
                                                 (dir / "capture" / "manifest.csv").string()});
  EXPECT_EQ(second.exit_status, 2) << second.err;
  EXPECT_NE(second.err.find("in use by another writer, pid " + std::to_string(first.pid())), std::string::npos)
      << second.err;
  EXPECT_NE(second.err.find((dir / "field.db").string()), std::string::npos) << second.err;
  const auto edit = run_process(DRAFTLAB_EXE, {"runs", "--db", (dir / "field.db").string(), "--edit", "1", "--set",
                                               "note=x", "--reason", "test"});
  EXPECT_EQ(edit.exit_status, 2) << edit.err;
  const auto listing = run_process(DRAFTLAB_EXE, {"runs", "--db", (dir / "field.db").string()});
  EXPECT_EQ(listing.exit_status, 0) << listing.err;
  ASSERT_EQ(first.wait(10s), 0) << first.err();
  const auto store = draftlab::store::Store::open_read_only((dir / "field.db").string());
  ASSERT_EQ(store.runs().size(), 1u);
  EXPECT_TRUE(store.runs()[0].ended_at_s.has_value());
  EXPECT_GE(export_readings(dir / "field.db").size(), 150u);
  fs::remove_all(dir);
}

TEST(LiveLogging, SigkillAtRandomMomentsNeverCorruptsAndLosesAtMostOneCommitInterval) {
  const fs::path dir = fresh_scratch_dir("live_sigkill");
  // Looping, so the stream outlasts the 20 kills.
  auto sim = start_sim(dir, profile(20.0), {"--loop"});
  const fs::path db = dir / "field.db";
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> after_ms(100, 600);
  constexpr double kRate_hz = 100.0, kCommit_s = 0.25;
  // The bound: one commit interval of lines at the simulator's rate, plus the line in flight.
  const long max_lost = static_cast<long>(std::ceil(kCommit_s * kRate_hz)) + 1;
  std::size_t runs_before = 0;
  long previous_total = 0, worst_lost = 0;
  for (int kill = 0; kill < 20; ++kill) {
    Child logger(DRAFTLAB_EXE, log_args(dir, 60.0));
    // Its run exists (committed at once) before the random moment is drawn.
    ASSERT_TRUE(wait_until(
        [&] {
          if (!fs::exists(db)) return false;
          try {
            return draftlab::store::Store::open_read_only(db.string()).runs().size() > runs_before;
          } catch (const std::exception&) {
            return false;
          }
        },
        10s))
        << logger.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(after_ms(rng)));
    const double killed_at_s = now_s();
    logger.signal(SIGKILL);
    ASSERT_EQ(logger.wait(10s), 128 + SIGKILL);

    ASSERT_EQ(integrity(db), "ok") << "after kill " << kill;
    auto store = draftlab::store::Store::open_existing(db.string());
    const auto runs = store.runs();
    ASSERT_EQ(runs.size(), runs_before + 1);
    runs_before = runs.size();
    const auto readings = export_readings(db);
    std::vector<StoredReading> mine;
    for (const auto& r : readings)
      if (r.run == runs.back().id) mine.push_back(r);
    // Earlier runs are untouched by later kills.
    EXPECT_EQ(static_cast<long>(readings.size() - mine.size()), previous_total);
    previous_total = static_cast<long>(readings.size());

    const auto lines = valid_lines(read_truth(dir / "truth.csv"));
    double last_kept_s = runs.back().info.started_at_s;
    if (!mine.empty()) {
      const auto start = align(mine, lines);
      ASSERT_TRUE(start.has_value()) << "kill " << kill << ": stored readings are not a gap-free run of the truth";
      last_kept_s = lines[*start + mine.size() - 1].sent_at_s;
    }
    long lost = 0;
    for (const auto& t : lines) lost += t.sent_at_s > last_kept_s && t.sent_at_s <= killed_at_s;
    EXPECT_LE(lost, max_lost) << "kill " << kill << " after " << mine.size() << " readings";
    worst_lost = std::max(worst_lost, lost);
  }
  std::printf("[ measured ] 20 SIGKILLs: worst lost tail %ld lines (bound %ld)\n", worst_lost, max_lost);
  fs::remove_all(dir);
}

// One stream-health policy: the live run's stored bytes, with their arrival times as a
// sidecar, replayed with the same options store the same readings and the same frozen events.
// The freeze (1 s of one value against --frozen-s 0.5) is flagged, and its repeats are stored
// by both, where replay's old rule dropped them.
TEST(LiveLogging, AReplayOfTheLiveCaptureStoresWhatTheLiveRunStored) {
  const fs::path dir = fresh_scratch_dir("live_replaylive");
  auto sim = start_sim(dir, profile(4.0, R"({"frozen": [{"at_s": 1.0, "duration_s": 1.0}]})"));
  const auto r = run_process(DRAFTLAB_EXE, log_args(dir, 2.5, {"--frozen-s", "0.5"}));
  ASSERT_EQ(r.exit_status, 0) << r.err;
  auto live = draftlab::store::Store::open_existing((dir / "field.db").string());
  ASSERT_EQ(live.runs().size(), 1u);
  const auto run = live.runs()[0].id;
  std::string bytes, sidecar = "offset,received_at_utc\n";
  for (const auto& c : live.raw(run)) {
    sidecar += std::to_string(c.offset) + "," + draftlab::format_utc(c.received_at_s) + "\n";
    bytes += c.bytes;
  }
  write_file(dir / "live.cap", bytes);
  write_file(dir / "live.times.csv", sidecar);
  write_file(dir / "manifest.csv", "file,kind,block,speed_kph,rake_deg,depth_cm\nlive.cap,run,1,3,45,25\n");
  const auto rp = run_process(DRAFTLAB_EXE, {"replay", "--db", (dir / "replayed.db").string(), "--manifest",
                                             (dir / "manifest.csv").string(), "--frozen-s", "0.5"});
  ASSERT_EQ(rp.exit_status, 0) << rp.err;
  auto replayed = draftlab::store::Store::open_existing((dir / "replayed.db").string());
  ASSERT_EQ(replayed.runs().size(), 1u);
  const auto a = live.readings(run), b = replayed.readings(replayed.runs()[0].id);
  ASSERT_GE(a.size(), 150u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].sequence, b[i].sequence);
    EXPECT_EQ(a[i].kN, b[i].kN) << i;
    EXPECT_EQ(a[i].mode, b[i].mode);
    EXPECT_EQ(a[i].raw, b[i].raw);
    EXPECT_NEAR(a[i].received_at_s, b[i].received_at_s, 0.0011) << i;  // the sidecar keeps milliseconds
  }
  const auto ea = live.events(run), eb = replayed.events(replayed.runs()[0].id);
  EXPECT_EQ(count_kind(ea, "frozen"), 1);
  EXPECT_EQ(count_kind(eb, "frozen"), 1);
  EXPECT_EQ(count_kind(ea, "frozen_end"), count_kind(eb, "frozen_end"));
  EXPECT_EQ(count_kind(ea, "garbage_burst"), count_kind(eb, "garbage_burst"));
  long rejected_a = 0, rejected_b = 0;  // the replay ends with the live run's cut last line
  for (const auto& e : ea) rejected_a += e.kind == "rejected" && e.reason != "partial";
  for (const auto& e : eb) rejected_b += e.kind == "rejected" && e.reason != "partial";
  EXPECT_EQ(rejected_a, rejected_b);
  fs::remove_all(dir);
}

// A run sheet through the binary, commands on stdin as the operator types them: redo excludes
// the earlier run, a note is acknowledged on the run on screen, an empty Enter starts nothing;
// a second `log --plan` on the same store resumes at the first run not logged.
TEST(LiveLogging, ARunSheetRedoesTakesNotesAndResumesThroughTheBinary) {
  const fs::path dir = fresh_scratch_dir("live_sheet");
  auto sim = start_sim(dir, profile(30.0), {"--loop"});
  const std::string sheet = write_file(dir / "sheet.csv",
                                       "run_order,kind,block,speed_kph,rake_deg,depth_cm,width_cm\n"
                                       "1,rolling,,,,,5\n2,run,1,3,45,25,5\n3,run,1,5,45,25,5\n");
  const std::vector<std::string> args = {"log",    "--db",   (dir / "field.db").string(),
                                         "--port", (dir / "usb-MSI_8000-if00").string(),
                                         "--plan", sheet, "--baud", "115200", "--status", "never"};
  auto said = [](Child& c, const std::string& text) {
    return wait_until([&] { return c.out().find(text) != std::string::npos; }, 10s);
  };
  {
    Child log(DRAFTLAB_EXE, args, true);
    ASSERT_TRUE(said(log, "next: 1/3")) << log.out() << log.err();
    log.write_stdin("\n");
    log.write_stdin("next\n");
    ASSERT_TRUE(said(log, "run 1: logging 1/3")) << log.out() << log.err();
    std::this_thread::sleep_for(300ms);
    log.write_stdin("next\n");
    ASSERT_TRUE(said(log, "run 2: logging 2/3")) << log.out();
    std::this_thread::sleep_for(300ms);
    log.write_stdin("note stone at 30 m\n");
    ASSERT_TRUE(said(log, "note stored on run 2 (2/3): stone at 30 m")) << log.out();
    log.write_stdin("redo\n");
    ASSERT_TRUE(said(log, "run 2 excluded: redone by the operator")) << log.out();
    ASSERT_TRUE(said(log, "run 3: logging 2/3")) << log.out();
    std::this_thread::sleep_for(300ms);
    log.write_stdin("stop\n");
    ASSERT_TRUE(said(log, "run 3 (done)")) << log.out();
    log.close_stdin();
    ASSERT_EQ(log.wait(10s), 0) << log.err();
    EXPECT_NE(log.err().find("empty line: nothing done"), std::string::npos) << log.err();
  }
  {
    auto store = draftlab::store::Store::open_existing((dir / "field.db").string());
    const auto runs = store.runs();
    ASSERT_EQ(runs.size(), 3u);
    EXPECT_TRUE(runs[1].excluded);
    EXPECT_EQ(runs[1].excluded_reason, "redone by the operator");
    EXPECT_FALSE(runs[2].excluded);
    EXPECT_EQ(count_kind(store.events(runs[1].id), "note"), 1);
  }
  Child again(DRAFTLAB_EXE, args, true);
  ASSERT_TRUE(said(again, "2 of 3 planned runs are already in the store; starting at 3/3")) << again.out();
  again.write_stdin("next\n");
  ASSERT_TRUE(said(again, "run 4: logging 3/3")) << again.out();
  std::this_thread::sleep_for(300ms);
  again.close_stdin();
  ASSERT_EQ(again.wait(10s), 0) << again.err();
  auto store = draftlab::store::Store::open_existing((dir / "field.db").string());
  ASSERT_EQ(store.runs().size(), 4u);
  EXPECT_EQ(store.runs()[3].info.speed_kph, 5.0);
  fs::remove_all(dir);
}

// The status through the binary: every line drawn on stderr, terminal escapes taken out, fits
// 80 columns and carries the treatment, the elapsed time and the --duration countdown.
TEST(LiveLogging, TheStatusFitsEightyColumnsWithTreatmentElapsedAndCountdown) {
  const fs::path dir = fresh_scratch_dir("live_status");
  auto sim = start_sim(dir, profile(4.0));
  auto args = log_args(dir, 1.5, {"--rolling-kN", "0.2", "--model", "mckyes"});
  for (auto& a : args)
    if (a == "never") a = "always";
  const auto r = run_process(DRAFTLAB_EXE, args);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::vector<std::string> lines;
  std::string line;
  for (std::size_t i = 0; i < r.err.size(); ++i) {
    const char c = r.err[i];
    if (c == '\x1b') {  // CSI: ESC [ parameters final-byte
      for (++i; i < r.err.size() && !(r.err[i] >= '@' && r.err[i] <= '~' && r.err[i] != '['); ++i) {
      }
      continue;
    }
    if (c == '\r' || c == '\n') {
      if (!line.empty()) lines.push_back(line);
      line.clear();
      continue;
    }
    line += c;
  }
  std::size_t firsts = 0;
  for (const auto& l : lines) {
    EXPECT_LE(l.size(), 80u) << l;
    if (l.rfind("run 1 b1 3km/h rake45 d25cm | 00:0", 0) == 0 && l.find("| stops in 00:0") != std::string::npos)
      ++firsts;
  }
  EXPECT_GE(firsts, 2u) << r.err;  // redrawn every 250 ms over 1.5 s
  fs::remove_all(dir);
}

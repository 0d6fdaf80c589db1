// msi-sim capture + manifest -> draftlab replay -> draftlab export, through the binaries.
// The expected specific draft of every run is computed from the simulator's own truth files:
// the median of the good lines it sent (less the first line of each stream, which the parser
// discards, and the repeats of a frozen value, flagged by the stream-health policy and left out
// by export --drop-frozen), minus the same median
// of the rolling run nearest in time, divided by the width (thesis 5.3.1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "draftlab/core/csv.hpp"
#include "draftlab/core/time.hpp"
#include "draftlab/runs/robust.hpp"
#include "draftlab/runs/summary.hpp"
#include "draftlab/store/store.hpp"
#include "helpers.hpp"
#include "run_process.hpp"

using namespace draftlab;
using draftlab::testing::run_process;
using namespace replay_test;
namespace fs = std::filesystem;

namespace {

// Two rolling runs, an hour apart, with different rolling resistance; four runs between and
// after them, so the nearest rolling run differs from run to run. Every fault is on.
const char* kProfile = R"({
  "rate_hz": 10, "format": "string1", "unit": "kN", "decimals": 2, "seed": 5,
  "start_utc": "2026-03-01T08:00:00Z", "gap_s": 30,
  "faults": {"stray_ff": true, "split_writes": true, "garbage_rate_hz": 0.5},
  "runs": [
    {"kind": "rolling", "duration_s": 15, "truth": {"steady_kN": 1.07, "noise_sd_kN": 0.08}},
    {"block": 1, "speed_kph": 3, "rake_deg": 30, "depth_cm": 15, "duration_s": 20,
     "extra": {"attained_depth_cm": 14.5, "run_order": 1, "soil_moisture_pct": 17.5},
     "truth": {"steady_kN": 3.02, "noise_sd_kN": 0.15, "spike_rate_hz": 0.3, "spike_amplitude_kN": 2,
               "start_transient_s": 2, "stop_transient_s": 2, "transient_from_kN": 1.07},
     "faults": {"stray_ff": true, "split_writes": true, "garbage_rate_hz": 1,
                "silence": [{"at_s": 6, "duration_s": 3}], "frozen": [{"at_s": 12, "duration_s": 3}]}},
    {"block": 1, "speed_kph": 5, "rake_deg": 45, "depth_cm": 25, "duration_s": 20,
     "extra": {"attained_depth_cm": 23.0, "run_order": 2, "soil_moisture_pct": 18.0},
     "truth": {"steady_kN": 5.82, "noise_sd_kN": 0.2}},
    {"block": 2, "speed_kph": 3, "rake_deg": 60, "depth_cm": 40, "duration_s": 20,
     "started_at_utc": "2026-03-01T09:00:00Z",
     "extra": {"attained_depth_cm": 38.0, "run_order": 3, "soil_moisture_pct": 19.0},
     "truth": {"steady_kN": 11.3, "noise_sd_kN": 0.4}},
    {"kind": "rolling", "duration_s": 15, "started_at_utc": "2026-03-01T09:05:00Z",
     "truth": {"steady_kN": 1.31, "noise_sd_kN": 0.08}},
    {"block": 2, "speed_kph": 5, "rake_deg": 75, "depth_cm": 15, "duration_s": 20, "width_cm": 7.5,
     "extra": {"attained_depth_cm": 15.5, "run_order": 4, "soil_moisture_pct": 16.0},
     "truth": {"steady_kN": 2.2, "noise_sd_kN": 0.1}}
  ]})";

struct Sim {
  fs::path dir;
  fs::path manifest;
};

Sim simulate(const std::string& name, const std::string& profile = kProfile) {
  Sim s{fresh_dir(name), {}};
  write(s.dir / "profile.json", profile);
  auto r = run_process(MSI_SIM_EXE, {"--profile", (s.dir / "profile.json").string(), "--out", (s.dir / "cap").string()});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  s.manifest = s.dir / "cap" / "manifest.csv";
  return s;
}

// The median of the values a stream should yield, from the simulator's per-line truth.
double truth_median(const fs::path& truth_csv) {
  auto t = csv::read_file(truth_csv.string());
  std::vector<double> kN;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (t.cell(r, t.require_column("kind")) == "valid" && t.integer(r, t.require_column("line")) > 1)
      kN.push_back(t.number(r, t.require_column("kN")));
  return median(kN);
}

std::string replay(const fs::path& db, const fs::path& manifest, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"replay", "--db", db.string(), "--manifest", manifest.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = run_process(DRAFTLAB_EXE, args);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  return r.out;
}

// Everything a replay stores about its runs (the session's ingest time aside).
std::string dump(const fs::path& db) {
  auto s = store::Store::open_existing(db.string());
  std::ostringstream out;
  out.precision(17);
  for (const auto& run : s.runs()) {
    out << run.id << run.info.kind << run.info.started_at_s << *run.ended_at_s << run.info.source << "\n";
    for (const auto& [k, v] : run.info.extras) out << k << "=" << v << "\n";
    for (const auto& r : s.readings(run.id)) out << r.sequence << "," << r.received_at_s << "," << r.kN << r.mode << r.raw;
    for (const auto& e : s.events(run.id)) out << e.kind << e.reason << e.at_s << e.count << e.raw << "\n";
    for (const auto& c : s.raw(run.id)) out << c.offset << "," << c.received_at_s << c.bytes;
  }
  return out.str();
}

}  // namespace

TEST(ReplayEndToEnd, SpecificDraftEqualsTheOneComputedFromTheSimulatorsTruth) {
  auto sim = simulate("e2e");
  const auto db = sim.dir / "store.db";
  // The 3 s freeze of run 2 is flagged at 2 s and its repeats left out when asked.
  replay(db, sim.manifest, {"--frozen-s", "2"});
  const auto csv_path = sim.dir / "measured.csv";
  auto r = run_process(DRAFTLAB_EXE, {"export", "--db", db.string(), "--csv", csv_path.string(), "--drop-frozen"});
  ASSERT_EQ(r.exit_status, 0) << r.err;

  const auto cap = sim.dir / "cap";
  const double rolling_early = truth_median(cap / "run_001.truth.csv");
  const double rolling_late = truth_median(cap / "run_005.truth.csv");
  // Runs 2 and 3 (08:00-08:03) are nearest the first rolling run, run 4 (09:00) and 6 (09:06)
  // the second (09:05).
  struct Expect {
    const char* truth;
    double rolling_kN, width_cm, rake_deg;
  };
  const std::vector<Expect> expect = {{"run_002.truth.csv", rolling_early, 5, 30},
                                      {"run_003.truth.csv", rolling_early, 5, 45},
                                      {"run_004.truth.csv", rolling_late, 5, 60},
                                      {"run_006.truth.csv", rolling_late, 7.5, 75}};
  auto t = csv::read_file(csv_path.string());
  ASSERT_EQ(t.rows.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    const double want = (truth_median(cap / expect[i].truth) - expect[i].rolling_kN) / expect[i].width_cm;
    EXPECT_NEAR(t.number(i, t.require_column("measured_kN_per_cm")), want, 1e-9) << expect[i].truth;
    EXPECT_EQ(t.number(i, t.require_column("rake_deg")), expect[i].rake_deg);
    EXPECT_EQ(t.number(i, t.require_column("width_cm")), expect[i].width_cm);
  }
  // The extra columns of the profile are carried to the measured dataset.
  EXPECT_EQ(t.cell(0, t.require_column("attained_depth_cm")), "14.5");
  EXPECT_EQ(t.cell(2, t.require_column("run_order")), "3");
  EXPECT_EQ(t.cell(3, t.require_column("soil_moisture_pct")), "16");
  EXPECT_EQ(t.cell(2, t.require_column("started_at_utc")), "2026-03-01T09:00:00.000Z");
  // And the treatment columns read as treatments by stats, predict and loop.
  EXPECT_EQ(csv::read_treatments(t).size(), 4u);
}

TEST(ReplayEndToEnd, ReplayingTheSameCaptureTwiceStoresTheSame) {
  auto sim = simulate("twice");
  replay(sim.dir / "a.db", sim.manifest);
  replay(sim.dir / "b.db", sim.manifest);
  const auto a = dump(sim.dir / "a.db");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, dump(sim.dir / "b.db"));
  // Into the same store again: recognised, nothing added.
  const auto out = replay(sim.dir / "a.db", sim.manifest);
  EXPECT_NE(out.find("already replayed"), std::string::npos);
  EXPECT_EQ(a, dump(sim.dir / "a.db"));
  EXPECT_EQ(store::Store::open_existing((sim.dir / "a.db").string()).sessions().size(), 1u);
}

TEST(ReplayEndToEnd, StoredRawBytesReplayToTheSameReadings) {
  auto sim = simulate("raw");
  const auto db = sim.dir / "store.db";
  replay(db, sim.manifest);
  auto s = store::Store::open_existing(db.string());
  for (const auto& run : s.runs()) {
    std::string bytes;
    for (const auto& c : s.raw(run.id)) bytes += c.bytes;
    const auto file = slurp(sim.dir / "cap" / run.info.source);
    EXPECT_EQ(bytes, file) << run.info.source;  // every byte of the capture, in order
  }
}

TEST(ReplayEndToEnd, ThesisRollingResistanceSampleGives107) {
  // Thesis Table 5.2's seven readings as an MSI string-1 capture (after a first line the
  // parser discards), replayed at the nominal rate without a sidecar.
  auto dir = fresh_dir("thesis");
  auto t = csv::read_file(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_rolling_resistance_kN.csv");
  std::string capture = "   0.00 kN GROSS\r\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    char line[32];
    std::snprintf(line, sizeof line, "%7.2f kN GROSS\r\n", t.number(r, 1));
    capture += line;
  }
  write(dir / "rolling.cap", capture);
  write(dir / "manifest.csv",
        "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc\n"
        "rolling.cap,rolling,,,,,5,2026-03-01T08:00:00Z\n");
  replay(dir / "store.db", dir / "manifest.csv", {"--nominal-hz", "1"});
  auto s = store::Store::open_existing((dir / "store.db").string());
  auto sums = runs::summarise(s);
  ASSERT_EQ(sums.size(), 1u);
  EXPECT_EQ(sums[0].count, 7u);
  EXPECT_DOUBLE_EQ(*sums[0].median_kN, 1.07);  // thesis Table 5.2
  auto r = run_process(DRAFTLAB_EXE, {"runs", "--db", (dir / "store.db").string()});
  EXPECT_NE(r.out.find("1.07"), std::string::npos) << r.out;
}

TEST(ReplayEndToEnd, ReadingsExportHasEveryReadingWithUtcTimes) {
  auto sim = simulate("readings");
  const auto db = sim.dir / "store.db";
  replay(db, sim.manifest);
  const auto path = sim.dir / "readings.csv";
  auto r = run_process(DRAFTLAB_EXE, {"export", "--db", db.string(), "--csv", path.string(), "--readings"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  auto t = csv::read_file(path.string());
  EXPECT_EQ(t.header, std::vector<std::string>({"run", "sequence", "received_at_utc", "kN", "mode"}));
  auto s = store::Store::open_existing(db.string());
  std::size_t stored = 0;
  for (const auto& run : s.runs()) stored += s.readings(run.id).size();
  EXPECT_EQ(t.rows.size(), stored);
  for (std::size_t i = 0; i < t.rows.size(); ++i) ASSERT_TRUE(parse_utc(t.cell(i, 2))) << t.cell(i, 2);
  EXPECT_EQ(t.cell(0, 4), "gross");
}

TEST(ReplayEndToEnd, RealTimeReplayStoresWhatMaxRateStores) {
  const std::string profile = R"({"rate_hz": 20, "faults": {"split_writes": true}, "runs": [
      {"kind": "rolling", "duration_s": 0.5, "truth": {"steady_kN": 1.0, "noise_sd_kN": 0.1}}]})";
  auto sim = simulate("realtime", profile);
  replay(sim.dir / "max.db", sim.manifest);
  replay(sim.dir / "rt.db", sim.manifest, {"--rate", "realtime"});
  EXPECT_EQ(dump(sim.dir / "max.db"), dump(sim.dir / "rt.db"));
}

TEST(ReplayEndToEnd, ExportRefusesRunsWithoutRollingResistance) {
  const std::string profile = R"({"runs": [{"block": 1, "speed_kph": 3, "rake_deg": 30, "depth_cm": 15,
      "duration_s": 2, "truth": {"steady_kN": 3.0, "noise_sd_kN": 0.1}}]})";
  auto sim = simulate("norolling", profile);
  replay(sim.dir / "store.db", sim.manifest);
  const auto out = (sim.dir / "m.csv").string();
  auto r = run_process(DRAFTLAB_EXE, {"export", "--db", (sim.dir / "store.db").string(), "--csv", out});
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_NE(r.err.find("rolling"), std::string::npos) << r.err;
  auto given = run_process(DRAFTLAB_EXE,
                           {"export", "--db", (sim.dir / "store.db").string(), "--csv", out, "--rolling-kN", "1.07"});
  EXPECT_EQ(given.exit_status, 0) << given.err;
}

TEST(ReplayEndToEnd, ThesisProfileReproducesAppendixB) {
  // firmware-sim/profiles/thesis_appendix_b.json holds, for each of the thesis's 96 runs, a
  // noise-free gross force of 1.07 kN (Table 5.2) + 5 cm x the Appendix B specific draft. The
  // chain msi-sim -> replay -> export must give Appendix B back.
  auto dir = fresh_dir("thesis_profile");
  auto sim = run_process(MSI_SIM_EXE, {"--profile", std::string(DRAFTLAB_SOURCE_DIR) + "/firmware-sim/profiles/thesis_appendix_b.json",
                                       "--out", (dir / "cap").string(), "--faults", "split,stray-ff,garbage"});
  ASSERT_EQ(sim.exit_status, 0) << sim.err;
  // Noise-free lines repeat exactly: with the default policy they are flagged frozen and every
  // one stays stored and counted (the old replay rule dropped all but the first).
  replay(dir / "store.db", dir / "cap" / "manifest.csv");
  {
    auto s = store::Store::open_existing((dir / "store.db").string());
    std::size_t flagged = 0;
    for (const auto& sum : runs::summarise(s)) {
      EXPECT_EQ(sum.count, sum.stored) << "run " << sum.run.id;
      EXPECT_GT(sum.count, 1u) << "run " << sum.run.id;
      flagged += sum.frozen_events;
    }
    EXPECT_GT(flagged, 0u);
  }
  auto r = run_process(DRAFTLAB_EXE, {"export", "--db", (dir / "store.db").string(), "--csv", (dir / "m.csv").string()});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  auto got = csv::read_file((dir / "m.csv").string());
  auto thesis = csv::read_file(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv");
  ASSERT_EQ(got.rows.size(), thesis.rows.size());
  for (std::size_t i = 0; i < got.rows.size(); ++i) {
    for (const char* c : {"block", "speed_kph", "rake_deg", "depth_cm"})
      EXPECT_EQ(got.number(i, got.require_column(c)), thesis.number(i, thesis.require_column(c))) << i << c;
    EXPECT_NEAR(got.number(i, got.require_column("measured_kN_per_cm")),
                thesis.number(i, thesis.require_column("measured_kN_per_cm")), 1e-9)
        << "row " << i;
    EXPECT_EQ(got.integer(i, got.require_column("run_order")), static_cast<long>(i + 1));
  }
}

TEST(ReplayEndToEnd, RunsEditIsLoggedAndABadFieldIsRefused) {
  const std::string profile = R"({"runs": [{"block": 1, "speed_kph": 3, "rake_deg": 30, "depth_cm": 15,
      "duration_s": 2, "truth": {"steady_kN": 3.0, "noise_sd_kN": 0.1}}]})";
  auto sim = simulate("edit", profile);
  const auto db = (sim.dir / "store.db").string();
  replay(db, sim.manifest);
  auto ok = run_process(DRAFTLAB_EXE, {"runs", "--db", db, "--edit", "1", "--set", "depth_cm=25", "--reason",
                                       "depth gauge misread"});
  ASSERT_EQ(ok.exit_status, 0) << ok.err;
  // A reader: a writer held open here would, rightly, make the edits below refused.
  auto s = store::Store::open_read_only(db);
  EXPECT_EQ(*s.runs()[0].info.depth_cm, 25.0);
  ASSERT_EQ(s.edits().size(), 1u);
  EXPECT_EQ(s.edits()[0].reason, "depth gauge misread");
  auto bad = run_process(DRAFTLAB_EXE, {"runs", "--db", db, "--edit", "1", "--set", "readings=0", "--reason", "x"});
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.err.find("field 'readings'"), std::string::npos) << bad.err;
  EXPECT_EQ(s.edits().size(), 1u);
}

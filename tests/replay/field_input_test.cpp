// Bad and awkward input through the command line, as a user in the field gives it: edits that
// must be checked as the manifest is, runs that cannot give a dataset row, replays of the same
// captures under a reworded manifest, captures outside the manifest's folder.
#include <gtest/gtest.h>

#include <cstdio>

#include "draftlab/core/csv.hpp"
#include "draftlab/store/store.hpp"
#include "helpers.hpp"
#include "run_process.hpp"

using namespace draftlab;
using draftlab::testing::run_process;
using namespace replay_test;
namespace fs = std::filesystem;

namespace {

// An MSI string-1 capture of the given gross forces, after a first line the parser discards.
std::string capture(const std::vector<double>& kN) {
  std::string out = "   0.00 kN GROSS\r\n";
  for (double v : kN) {
    char line[32];
    std::snprintf(line, sizeof line, "%7.2f kN GROSS\r\n", v);
    out += line;
  }
  return out;
}

const char* kHeader = "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc\n";

// A rolling run at 1.0 kN, a run at 3.0-3.2 kN, an empty run (stopped at once), a second rolling run.
fs::path field_day(const std::string& name) {
  auto dir = fresh_dir(name);
  write(dir / "rolling.cap", capture({1.0, 1.0, 1.0}));
  write(dir / "run.cap", capture({3.0, 3.1, 3.2}));
  write(dir / "empty.cap", "");
  write(dir / "rolling2.cap", capture({1.0, 1.0, 1.0}));
  write(dir / "manifest.csv", std::string(kHeader) +
                                  "rolling.cap,rolling,,,,,5,2026-03-01T08:00:00Z\n"
                                  "run.cap,run,1,3,30,15,5,2026-03-01T08:01:00Z\n"
                                  "empty.cap,run,1,5,30,15,5,2026-03-01T08:02:00Z\n"
                                  "rolling2.cap,rolling,,,,,5,2026-03-01T08:03:00Z\n");
  auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", (dir / "store.db").string(), "--manifest",
                                      (dir / "manifest.csv").string(), "--nominal-hz", "1"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  return dir;
}

}  // namespace

// The manifest refuses a negative depth, a fractional block and NaN (core/treatment validate);
// an edit must refuse them the same way, name the field, and log nothing.
TEST(FieldInput, RunsEditRefusesWhatTheManifestRefuses) {
  const auto dir = field_day("edit_checks");
  const auto db = (dir / "store.db").string();
  for (const auto& [set, field] : std::vector<std::pair<std::string, std::string>>{
           {"depth_cm=-5", "depth_cm"}, {"block=1.5", "block"}, {"depth_cm=nan", "depth_cm"},
           {"speed_kph=inf", "speed_kph"}, {"rake_deg=120", "rake_deg"}, {"width_cm=0", "width_cm"},
           {"replicate=0", "replicate"}, {"kind=dry", "kind"}, {"block=-2", "block"}}) {
    auto r = run_process(DRAFTLAB_EXE, {"runs", "--db", db, "--edit", "2", "--set", set, "--reason", "test"});
    EXPECT_EQ(r.exit_status, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find("field '" + field + "'"), std::string::npos) << set << ": " << r.err;
  }
  {
    // A reader: a writer held here would (rightly) make the edit below wait its turn.
    const auto s = store::Store::open_read_only(db);
    EXPECT_TRUE(s.edits().empty());
    EXPECT_EQ(*s.runs()[1].info.depth_cm, 15.0);
  }
  auto ok = run_process(DRAFTLAB_EXE, {"runs", "--db", db, "--edit", "2", "--set", "block=2", "--reason", "test"});
  EXPECT_EQ(ok.exit_status, 0) << ok.err;
}

// An empty run, and a rolling run turned into a run by an edit (no treatment), have no row to
// give: the rest of the store still exports, and each left-out run is named on stderr. The one
// row left is (median 3.1 - rolling 1.0) / 5 cm = 0.42 kN/cm (thesis 5.3.1).
TEST(FieldInput, ExportLeavesOutEmptyRunsAndRunsWithoutTreatment) {
  const auto dir = field_day("export_left_out");
  const auto db = (dir / "store.db").string();
  auto e = run_process(DRAFTLAB_EXE, {"runs", "--db", db, "--edit", "4", "--set", "kind=run", "--reason", "mislabelled"});
  ASSERT_EQ(e.exit_status, 0) << e.err;
  const auto out = (dir / "measured.csv").string();
  auto r = run_process(DRAFTLAB_EXE, {"export", "--db", db, "--csv", out, "--rolling-kN", "1.0"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("run 3 left out of the dataset: no readings"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run 4 left out of the dataset: no treatment"), std::string::npos) << r.err;
  auto t = csv::read_file(out);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_NEAR(t.number(0, t.require_column("measured_kN_per_cm")), 0.42, 1e-12);
  auto readings = run_process(DRAFTLAB_EXE, {"export", "--db", db, "--csv", out, "--readings"});
  EXPECT_EQ(readings.exit_status, 0) << readings.err;
}

// R's read.csv, pandas and Excel take line 1 as the header: no '#' line may come before it. The
// provenance (store, options, each run's median and rolling resistance, why a run is left out)
// is in FILE.meta.json beside it.
TEST(FieldInput, ExportsStartWithTheHeaderAndKeepProvenanceBeside) {
  const auto dir = field_day("export_header");
  const auto db = (dir / "store.db").string();
  const auto out = (dir / "measured.csv").string();
  auto r = run_process(DRAFTLAB_EXE, {"export", "--db", db, "--csv", out});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::string text = slurp(out);
  EXPECT_EQ(text.rfind("block,speed_kph,rake_deg,depth_cm,width_cm,replicate,measured_kN_per_cm,started_at_utc,", 0),
            0u)
      << text.substr(0, 200);
  EXPECT_EQ(text.find("\n#"), std::string::npos);
  const std::string meta = slurp(out + ".meta.json");
  EXPECT_EQ(meta.rfind("{\n  \"draftlab_version\": ", 0), 0u) << meta;
  EXPECT_NE(meta.find("\"database\": \"" + db + "\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"left_out\": \"no readings\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"median_kN\": 3.1"), std::string::npos) << meta;
  auto readings = run_process(DRAFTLAB_EXE, {"export", "--db", db, "--csv", out, "--readings"});
  ASSERT_EQ(readings.exit_status, 0) << readings.err;
  EXPECT_EQ(slurp(out).rfind("run,sequence,received_at_utc,kN,mode\n", 0), 0u);
  // An --csv that is a folder is the user's mistake: exit 2 naming it, and nothing written.
  auto folder = run_process(DRAFTLAB_EXE, {"export", "--db", db, "--csv", dir.string()});
  EXPECT_EQ(folder.exit_status, 2) << folder.err;
  EXPECT_NE(folder.err.find(dir.string() + ": field '--csv': is a folder"), std::string::npos) << folder.err;
}

namespace {

std::string replay_out(const fs::path& db, const fs::path& manifest, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"replay", "--db", db.string(), "--manifest", manifest.string(), "--nominal-hz", "1"};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = run_process(DRAFTLAB_EXE, args);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  return r.out;
}

std::string crlf(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
  return out;
}

}  // namespace

// The same captures and treatments under a manifest with a new comment, CRLF line endings,
// quoted fields and its rows in another order are the same replay: nothing stored twice. A
// changed depth is a new replay.
TEST(FieldInput, ReplayRecognisesTheSameCapturesUnderARewordedManifest) {
  const auto dir = field_day("reworded");
  const auto db = dir / "store.db";
  write(dir / "manifest2.csv", crlf("# re-typed after the field day\n" + std::string(kHeader) +
                                    "\"run.cap\",run,1,3,30,15,5,2026-03-01T08:01:00Z\n"
                                    "rolling.cap,rolling,,,,,5,2026-03-01T08:00:00Z\n"
                                    "empty.cap,run,1,5,30,15,5,2026-03-01T08:02:00Z\n"
                                    "rolling2.cap,rolling,,,,,5,2026-03-01T08:03:00Z\n"));
  EXPECT_NE(replay_out(db, dir / "manifest2.csv").find("already replayed"), std::string::npos);
  EXPECT_EQ(store::Store::open_existing(db.string()).sessions().size(), 1u);
  write(dir / "manifest3.csv", std::string(kHeader) + "run.cap,run,1,3,30,25,5,2026-03-01T08:01:00Z\n");
  EXPECT_EQ(replay_out(db, dir / "manifest3.csv").find("already replayed"), std::string::npos);
  EXPECT_EQ(store::Store::open_existing(db.string()).sessions().size(), 2u);
}

// A manifest names captures under its own folder; "../", an absolute path elsewhere and a
// symbolic link out of the folder are refused (exit 2, the row's file field named, the store
// not created) unless --allow-outside.
TEST(FieldInput, ManifestCapturesOutsideItsFolderNeedAllowOutside) {
  auto dir = fresh_dir("outside");
  fs::create_directories(dir / "day" / "sub");
  write(dir / "elsewhere.cap", capture({1.0, 1.0}));
  write(dir / "day" / "sub" / "inside.cap", capture({1.0, 1.0}));
  fs::create_symlink(dir / "elsewhere.cap", dir / "day" / "link.cap");
  const auto db = dir / "store.db";
  for (const std::string& file : {std::string("../elsewhere.cap"), (dir / "elsewhere.cap").string(),
                                   std::string("link.cap"), std::string("sub/../../elsewhere.cap")}) {
    write(dir / "day" / "manifest.csv", std::string(kHeader) + file + ",rolling,,,,,5,2026-03-01T08:00:00Z\n");
    auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", db.string(), "--manifest", (dir / "day" / "manifest.csv").string()});
    EXPECT_EQ(r.exit_status, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find("manifest.csv:2: field 'file'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--allow-outside"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db));
  }
  replay_out(db, dir / "day" / "manifest.csv", {"--allow-outside"});
  EXPECT_TRUE(fs::exists(db));
  write(dir / "day" / "manifest.csv", std::string(kHeader) + "sub/inside.cap,rolling,,,,,5,2026-03-01T08:00:00Z\n");
  replay_out(dir / "store2.db", dir / "day" / "manifest.csv");
}

// The field day's desk end through the binary: a run excluded by `runs --edit` stays stored,
// is named by `runs`, and is left out of `export` and `stats` unless asked; notes reach `runs`
// and `export`. The store is made by `replay` from string-1 captures at 1 Hz, so every draft is
// arithmetic on the lines written here (thesis 5.3.1: (median - rolling) / width).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "run_process.hpp"

using draftlab::testing::run_process;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  auto dir = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "app" / "tmp" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// NaN in the values stands for a garbage line.
std::string capture(const std::vector<double>& kN) {
  std::string out = "   0.00 kN GROSS\r\n";  // the first line, dropped as a possible fragment
  for (double v : kN) {
    char line[32];
    std::snprintf(line, sizeof line, "%7.2f kN GROSS\r\n", v);
    out += std::isnan(v) ? std::string("garbage\r\n") : std::string(line);
  }
  return out;
}

// Rolling 1.00 kN; run 2 (block 1) 3.50 kN -> 0.5 kN/cm, with one garbage line; run 3
// (block 2) median 6.00 kN -> 1.0 kN/cm, with 6.00 held for 4 s at 1 Hz: longer than the
// default 3 s, so flagged frozen (and kept).
fs::path field_store(const fs::path& dir) {
  write(dir / "rolling.cap", capture({1.0, 1.0, 1.0}));
  write(dir / "a.cap", capture({3.5, std::nan(""), 3.4, 3.6}));
  write(dir / "b.cap", capture({6.1, 5.9, 6.0, 6.0, 6.0, 6.0, 6.0, 6.2}));
  write(dir / "manifest.csv",
        "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc,note\n"
        "rolling.cap,rolling,,,,,5,2026-03-01T08:00:00Z,\n"
        "a.cap,run,1,3,45,25,5,2026-03-01T08:01:00Z,\n"
        "b.cap,run,2,3,45,25,5,2026-03-01T08:02:00Z,wet patch\n");
  const auto db = dir / "store.db";
  auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", db.string(), "--manifest", (dir / "manifest.csv").string(),
                                      "--nominal-hz", "1"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  return db;
}

}  // namespace

TEST(FieldDay, AnExcludedRunIsNamedByRunsAndLeftOutOfExportUnlessAsked) {
  const auto dir = fresh_dir("excluded");
  const auto db = field_store(dir);
  auto edit = run_process(DRAFTLAB_EXE, {"runs", "--db", db.string(), "--edit", "2", "--set", "excluded=yes",
                                         "--reason", "tine hit a stone"});
  ASSERT_EQ(edit.exit_status, 0) << edit.err;

  auto runs = run_process(DRAFTLAB_EXE, {"runs", "--db", db.string()});
  ASSERT_EQ(runs.exit_status, 0) << runs.err;
  EXPECT_NE(runs.out.find("#   run 2: tine hit a stone"), std::string::npos) << runs.out;
  EXPECT_NE(runs.out.find("note: wet patch"), std::string::npos) << runs.out;
  EXPECT_EQ(runs.out.find("EXCLUDED"), std::string::npos) << runs.out;
  auto all = run_process(DRAFTLAB_EXE, {"runs", "--db", db.string(), "--include-excluded"});
  EXPECT_NE(all.out.find("EXCLUDED: tine hit a stone"), std::string::npos) << all.out;

  const auto csv = dir / "measured.csv";
  auto ex = run_process(DRAFTLAB_EXE, {"export", "--db", db.string(), "--csv", csv.string()});
  ASSERT_EQ(ex.exit_status, 0) << ex.err;
  auto t = draftlab::csv::read_file(csv.string());
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.cell(0, t.require_column("block")), "2");
  EXPECT_DOUBLE_EQ(t.number(0, t.require_column("measured_kN_per_cm")), (6.0 - 1.0) / 5.0);
  EXPECT_EQ(t.cell(0, t.require_column("note")), "wet patch");
  EXPECT_FALSE(t.column("excluded"));

  ex = run_process(DRAFTLAB_EXE, {"export", "--db", db.string(), "--csv", csv.string(), "--include-excluded"});
  ASSERT_EQ(ex.exit_status, 0) << ex.err;
  t = draftlab::csv::read_file(csv.string());
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.cell(0, t.require_column("excluded")), "tine hit a stone");
  EXPECT_DOUBLE_EQ(t.number(0, t.require_column("measured_kN_per_cm")), (3.5 - 1.0) / 5.0);
  EXPECT_EQ(t.cell(1, t.require_column("excluded")), "");

  // Included again: the edit is logged and the run is back.
  edit = run_process(DRAFTLAB_EXE, {"runs", "--db", db.string(), "--edit", "2", "--set", "excluded=no",
                                    "--reason", "the stone was after the run"});
  ASSERT_EQ(edit.exit_status, 0) << edit.err;
  ex = run_process(DRAFTLAB_EXE, {"export", "--db", db.string(), "--csv", csv.string()});
  EXPECT_EQ(draftlab::csv::read_file(csv.string()).rows.size(), 2u);
  fs::remove_all(dir);
}

// `stats` on a dataset with an excluded column: the same tables as on the dataset without the
// excluded rows (the thesis's Appendix B, less its first row).
TEST(FieldDay, StatsLeavesRowsMarkedExcludedOut) {
  const auto dir = fresh_dir("stats");
  std::ifstream in(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv");
  std::string header, line;
  std::getline(in, header);
  std::ostringstream marked, without;
  marked << header << ",excluded\n";
  without << header << "\n";
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    marked << line << "," << (first ? "redone by the operator" : "") << "\n";
    if (!first) without << line << "\n";
    first = false;
  }
  write(dir / "marked.csv", marked.str());
  write(dir / "without.csv", without.str());
  auto a = run_process(DRAFTLAB_EXE, {"stats", "--csv", (dir / "marked.csv").string()});
  auto b = run_process(DRAFTLAB_EXE, {"stats", "--csv", (dir / "without.csv").string()});
  ASSERT_EQ(a.exit_status, 0) << a.err;
  ASSERT_EQ(b.exit_status, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.err.find("1 excluded rows left out"), std::string::npos) << a.err;
  auto c = run_process(DRAFTLAB_EXE, {"stats", "--csv", (dir / "marked.csv").string(), "--include-excluded"});
  ASSERT_EQ(c.exit_status, 0) << c.err;
  EXPECT_NE(c.out, b.out);
  fs::remove_all(dir);
}

// show, right after a run: its figures and events as text, its trace as a PNG and a page.
TEST(FieldDay, ShowGivesARunsFiguresEventsAndTrace) {
  const auto dir = fresh_dir("show");
  const auto db = field_store(dir);
  auto r = run_process(DRAFTLAB_EXE, {"show", "--db", db.string(), "--run", "3"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("Run 3: block 2, 3 km/h, rake 45 deg, depth 25 cm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 readings stored"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("median 6.000 kN"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rolling 1.000 kN (run 1); net 5.000 kN = 1.0000 kN/cm"), std::string::npos) << r.out;
  // One line a second from 0 s (the first, dropped): 6.00 from 3 s to 7 s, changed at 8 s.
  EXPECT_NE(r.out.find("   3.00-   8.00 s  frozen"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FFF"), std::string::npos) << r.out;  // marked under the trace
  EXPECT_NE(r.out.find("note: wet patch"), std::string::npos) << r.out;
  auto garbage = run_process(DRAFTLAB_EXE, {"show", "--db", db.string(), "--run", "2"});
  ASSERT_EQ(garbage.exit_status, 0) << garbage.err;
  EXPECT_NE(garbage.out.find("2 lines rejected"), std::string::npos) << garbage.out;  // the first, and the garbage
  EXPECT_NE(garbage.out.find("   2.00 s          rejected line partial"), std::string::npos) << garbage.out;

  const auto png = dir / "run3.png";
  auto drawn = run_process(DRAFTLAB_EXE, {"show", "--db", db.string(), "--run", "3", "--png", png.string(), "--html",
                                          (dir / "page").string()});
  ASSERT_EQ(drawn.exit_status, 0) << drawn.err;
  std::ifstream in(png, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "\x89PNG");
  std::ifstream page(dir / "page" / "index.html");
  std::stringstream html;
  html << page.rdbuf();
  EXPECT_NE(html.str().find("data:image/png;base64"), std::string::npos);
  EXPECT_NE(html.str().find("frozen"), std::string::npos);

  auto missing = run_process(DRAFTLAB_EXE, {"show", "--db", db.string(), "--run", "9"});
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("--run"), std::string::npos) << missing.err;
  fs::remove_all(dir);
}

#include "draftlab/compare/traces.hpp"

#include <gtest/gtest.h>

#include <QImage>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "draftlab/store/store.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;
using namespace draftlab;
using draftlab::testing::run_process;

namespace {

const std::string kThesis =
    std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";
constexpr double kT0 = 1.7e9;  // epoch seconds of the session

// A store with a dry run (1.07 kN throughout, the thesis's rolling resistance) and a run that
// ramps 0, 2, 4 kN, holds 6 kN for 30 readings and ramps down 4, 2, 0, at 10 readings a second.
fs::path make_store(const fs::path& dir) {
  const fs::path db = dir / "field.db";
  auto s = store::Store::open(db.string());
  const auto session = s.begin_session("test", "", kT0);
  store::RunInfo rolling;
  rolling.kind = "rolling";
  rolling.started_at_s = kT0;
  const auto r1 = s.begin_run(session, rolling);
  for (int i = 0; i < 20; ++i) s.append_reading(r1, kT0 + 0.1 * i, 1.07, "gross", "");
  s.end_run(r1, kT0 + 2.0);
  store::RunInfo run;
  run.block = 1;
  run.speed_kph = 3;
  run.rake_deg = 30;
  run.depth_cm = 15;
  run.started_at_s = kT0 + 10.0;
  const auto r2 = s.begin_run(session, run);
  std::vector<double> kN = {0, 2, 4};
  kN.insert(kN.end(), 30, 6.0);
  kN.insert(kN.end(), {4, 2, 0});
  for (std::size_t i = 0; i < kN.size(); ++i)
    s.append_reading(r2, run.started_at_s + 0.1 * i, kN[i], "gross", "");
  s.end_run(r2, run.started_at_s + 4.0);
  s.commit();
  return db;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "compare" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

// Median of the run: 30 of 36 readings are 6 kN, so 6; minus the dry run's 1.07 kN, over the
// 5 cm tine: (6 - 1.07) / 5 = 0.986 kN/cm (thesis 5.3.1).
TEST(ForceTraces, CarryTheRunsMedianRollingResistanceAndSteadyWindow) {
  const auto db = make_store(scratch("traces"));
  const auto store = store::Store::open_existing(db.string());
  const auto traces = compare::force_traces(store);
  ASSERT_EQ(traces.size(), 2u);
  const auto& t = traces[1];
  EXPECT_EQ(t.kN.size(), 36u);
  EXPECT_DOUBLE_EQ(t.time_s.front(), 0.0);
  ASSERT_TRUE(t.median_kN);
  EXPECT_DOUBLE_EQ(*t.median_kN, 6.0);
  ASSERT_TRUE(t.rolling_kN);
  EXPECT_DOUBLE_EQ(*t.rolling_kN, 1.07);
  EXPECT_NE(t.summary.find("0.9860 kN/cm"), std::string::npos) << t.summary;
  // The steady window lies inside the ramps and covers the plateau (0.3 s to 3.2 s) but for
  // the smoothing at its edges.
  ASSERT_TRUE(t.steady_s);
  EXPECT_GE(t.steady_s->first, 0.1);
  EXPECT_LE(t.steady_s->first, 0.5);
  EXPECT_GE(t.steady_s->second, 3.0);
  EXPECT_LE(t.steady_s->second, 3.4);
  const auto f = compare::trace_figure(t);
  EXPECT_EQ(f.plot.bands.size(), 1u);
  EXPECT_EQ(f.plot.references.size(), 2u);
}

TEST(ForceTraces, CompareWithDbAddsATraceFigurePerRun) {
  const auto dir = scratch("cli_db");
  const auto db = make_store(dir);
  const auto r = run_process(DRAFTLAB_EXE, {"compare", "--measured", kThesis, "--predicted", kThesis, "--db",
                                            db.string(), "--html", (dir / "report").string()});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("traces=2 figures=13"), std::string::npos) << r.out;
  for (const char* name : {"trace_run1.png", "trace_run2.png"}) {
    QImage image(QString::fromStdString((dir / "report" / "figures" / name).string()));
    ASSERT_FALSE(image.isNull()) << name;
    std::size_t coloured = 0;
    for (int y = 0; y < image.height(); y += 2)
      for (int x = 0; x < image.width(); x += 2)
        if (QColor(image.pixel(x, y)).hsvSaturation() > 100) ++coloured;
    EXPECT_GT(coloured, 100u) << name;
  }
  std::ifstream in(dir / "report" / "index.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("Force traces"), std::string::npos);
}

TEST(ForceTraces, MissingDbIsBadInput) {
  const auto dir = scratch("cli_no_db");
  const auto r =
      run_process(DRAFTLAB_EXE, {"compare", "--measured", kThesis, "--predicted", kThesis, "--db",
                                 (dir / "absent.db").string(), "--html", (dir / "report").string()});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("absent.db"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "absent.db")) << "a missing store is not created";
}

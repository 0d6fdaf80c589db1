#include "draftlab/compare/compare.hpp"

#include <gtest/gtest.h>

#include <QImage>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "draftlab/core/csv.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;
using namespace draftlab;
using namespace draftlab::compare;
using draftlab::testing::run_process;

namespace {

const std::string kThesis =
    std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "compare" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A predictions file per treatment (no block), as `draftlab predict` writes one, derived from
// the thesis's EDEM column: the predicted value is the same in all four blocks (Appendix B),
// so block 1's rows carry it. `edit` may drop or change rows.
fs::path thesis_predictions(const fs::path& dir,
                            const std::function<bool(std::vector<std::string>&)>& edit = nullptr) {
  const auto table = csv::read_file(kThesis);
  const auto block = table.require_column("block");
  const fs::path out = dir / "predicted.csv";
  std::ofstream f(out);
  f << "speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (table.cell(r, block) != "1") continue;
    std::vector<std::string> row = {table.cell(r, table.require_column("speed_kph")),
                                    table.cell(r, table.require_column("rake_deg")),
                                    table.cell(r, table.require_column("depth_cm")),
                                    table.cell(r, table.require_column("predicted_kN_per_cm"))};
    if (edit && !edit(row)) continue;
    f << row[0] << "," << row[1] << "," << row[2] << "," << row[3] << "\n";
  }
  return out;
}

const TreatmentSummary& cell(const std::vector<TreatmentSummary>& cells, double speed, double rake,
                             double depth) {
  for (const auto& c : cells)
    if (c.treatment.speed_kph == speed && c.treatment.rake_deg == rake && c.treatment.depth_cm == depth)
      return c;
  throw std::out_of_range("no such cell");
}

}  // namespace

// Appendix B: 96 runs = 4 blocks x 2 speeds x 4 rakes x 3 depths, 24 treatments.
TEST(Join, ThesisMeasuredJoinsItsPerTreatmentPredictions) {
  const auto dir = scratch("join");
  const auto c = join(stats::read_measured(kThesis), stats::read_prediction_table(thesis_predictions(dir).string()));
  EXPECT_EQ(c.pairs.size(), 96u);
  const auto cells = per_treatment(c);
  ASSERT_EQ(cells.size(), 24u);
  // Treatment means over the blocks: oracle-thesis/out_thesis/depth_increase.csv (R), which
  // reproduces the thesis's Sec. 5.6.2 increase 15 -> 40 cm of 1.33 kN/cm at 30 deg, 3 km/h.
  const auto& shallow = cell(cells, 3, 30, 15);
  const auto& deep = cell(cells, 3, 30, 40);
  EXPECT_NEAR(shallow.measured_mean_kN_per_cm, 0.4025, 1e-12);
  EXPECT_NEAR(deep.measured_mean_kN_per_cm, 1.73, 1e-12);
  EXPECT_NEAR(deep.measured_mean_kN_per_cm - shallow.measured_mean_kN_per_cm, 1.3275, 1e-12);
  EXPECT_NEAR(shallow.predicted_kN_per_cm, 0.41, 1e-12);
  EXPECT_NEAR(cell(cells, 5, 75, 40).measured_mean_kN_per_cm, 3.05, 1e-12);
  EXPECT_EQ(shallow.runs, 4u);
  // Difference measured - predicted, percent of predicted: (0.4025 - 0.41) / 0.41 = -1.829 %.
  EXPECT_NEAR(shallow.difference_kN_per_cm, -0.0075, 1e-12);
  EXPECT_NEAR(*shallow.difference_percent, -0.0075 / 0.41 * 100.0, 1e-9);
}

// The mean of measured - predicted over the 96 runs is the thesis's paired t mean, Table 5.13
// (0.0063; R: 0.00625, oracle-thesis/out_thesis/paired_t.csv).
TEST(Join, MeanRunDifferenceIsThePairedTMean) {
  const auto c = join(stats::read_measured(kThesis), stats::read_prediction_table(kThesis));
  double sum = 0.0;
  for (const auto& p : c.pairs) sum += p.difference_kN_per_cm();
  EXPECT_NEAR(sum / static_cast<double>(c.pairs.size()), 0.00625, 1e-12);
}

// The thesis file read as predictions has a block column: each run joins its own block's row.
TEST(Join, PredictionsWithBlocksJoinBlockByBlock) {
  const auto measured = stats::read_measured(kThesis);
  const auto c = join(measured, stats::read_prediction_table(kThesis));
  for (const auto& p : c.pairs) {
    EXPECT_EQ(p.prediction.treatment.block, p.run.treatment.block);
    EXPECT_EQ(p.prediction.line, p.run.line);
  }
}

TEST(Join, MismatchesAreReportedTreatmentByTreatment) {
  const auto dir = scratch("mismatch");
  // Drop 3 km/h / 45 deg / 25 cm and move 5 km/h / 60 deg / 40 cm to 45 cm (a typo).
  const auto predicted = thesis_predictions(dir, [](std::vector<std::string>& row) {
    if (row[0] == "3" && row[1] == "45" && row[2] == "25") return false;
    if (row[0] == "5" && row[1] == "60" && row[2] == "40") row[2] = "45";
    return true;
  });
  try {
    join(stats::read_measured(kThesis), stats::read_prediction_table(predicted.string()));
    FAIL() << "joined silently";
  } catch (const MismatchError& e) {
    const auto& m = e.mismatches();
    ASSERT_EQ(m.size(), 3u) << e.what();
    // Measured rows of the dropped treatment: lines 6, 30, 54, 78 of Appendix B (block b at
    // line 24 (b - 1) + 6: header line 1, rows ordered speed, rake, depth within a block).
    EXPECT_EQ(m[0].where.file, kThesis);
    EXPECT_EQ(m[0].lines, (std::vector<long>{6, 30, 54, 78}));
    EXPECT_NE(m[0].message.find("speed 3 km/h, rake 45 deg, depth 25 cm"), std::string::npos);
    EXPECT_NE(m[1].message.find("speed 5 km/h, rake 60 deg, depth 40 cm"), std::string::npos);
    EXPECT_EQ(m[2].where.file, predicted.string());
    EXPECT_NE(m[2].message.find("depth 45 cm is predicted but has no measured run"), std::string::npos);
    const std::string what = e.what();
    EXPECT_NE(what.find(kThesis + ":6: "), std::string::npos) << what;
    EXPECT_NE(what.find("3 treatments"), std::string::npos) << what;
  }
}

TEST(Predictions, ConflictingDuplicateNamesBothLines) {
  const auto t =
      csv::parse("speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n3,30,15,0.41\n3,30,15,0.43\n", "p.csv");
  try {
    stats::prediction_table(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(std::string(e.what()).find("also line 2"), std::string::npos) << e.what();
  }
  // The same value twice (one prediction per replicate) is harmless.
  const auto same =
      csv::parse("speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n3,30,15,0.41\n3,30,15,0.41\n", "p.csv");
  EXPECT_EQ(stats::prediction_table(same).rows().size(), 1u);
}

TEST(Predictions, BlockAndBlockFreeRowsForOneTreatmentAreAmbiguous) {
  const auto t = csv::parse(
      "block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n,3,30,15,0.41\n2,3,30,15,0.43\n", "p.csv");
  EXPECT_THROW(stats::prediction_table(t), InputError);
}

TEST(Predictions, MissingColumnAndBadCellNameTheirPlace) {
  try {
    stats::prediction_table(csv::parse("speed_kph,rake_deg,depth_cm\n3,30,15\n", "p.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "predicted_kN_per_cm");
  }
  try {
    stats::prediction_table(
        csv::parse("speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n3,30,15,-0.2\n", "p.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().field, "predicted_kN_per_cm");
  }
}

// The one measured dataset and join rule (stats/measured_dataset.hpp): compare's join and the
// loop's join_predictions give every run the same prediction from a predictions file whose block
// is empty (the row holds for every block), and the file's values are the ones given.
TEST(MeasuredDataset, CompareAndLoopJoinAnEmptyBlockFileAlike) {
  const auto measured = stats::parse_measured(
      "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm\n1,3,45,15,0.56\n1,3,45,25,1.21\n"
      "2,3,45,15,0.57\n2,3,45,25,1.22\n",
      "m.csv");
  const auto predicted = stats::prediction_table(
      csv::parse("block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n,3,45,15,0.5\n,3,45,25,1.0\n", "p.csv"));
  const Comparison c = join(measured, predicted);
  stats::MeasuredDataset loop_view = measured;
  stats::join_predictions(loop_view, predicted);
  ASSERT_EQ(c.pairs.size(), measured.runs.size());
  const double expected[] = {0.5, 1.0, 0.5, 1.0};  // p.csv, by depth
  for (std::size_t i = 0; i < measured.runs.size(); ++i) {
    EXPECT_EQ(c.pairs[i].run.line, loop_view.runs[i].line);
    EXPECT_EQ(c.pairs[i].prediction.predicted_kN_per_cm, expected[i]);
    EXPECT_EQ(loop_view.runs[i].predicted_kN_per_cm, expected[i]);
  }
  // A measured treatment the file does not predict fails both, naming the measured line.
  const auto partial = stats::prediction_table(
      csv::parse("block,speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n,3,45,15,0.5\n", "p.csv"));
  try {
    join(measured, partial);
    FAIL();
  } catch (const MismatchError& e) {
    EXPECT_EQ(e.where().file, "m.csv");
    EXPECT_EQ(e.where().line, 3);
  }
  try {
    stats::join_predictions(loop_view, partial);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "m.csv");
    EXPECT_EQ(e.where().line, 3);
  }
}

// The live logger's lookups.
TEST(Live, PredictionForTheTreatmentBeingRun) {
  const auto p = stats::prediction_table(
      csv::parse("speed_kph,rake_deg,depth_cm,predicted_kN_per_cm\n3,30,15,0.41\n", "p.csv"));
  Treatment t;
  t.block = 2;
  t.speed_kph = 3;
  t.rake_deg = 30;
  t.depth_cm = 15;
  EXPECT_EQ(predicted_for(p, t), 0.41);
  EXPECT_EQ(prediction_text(p, t), "predicted 0.410 kN/cm");
  t.depth_cm = 25;
  EXPECT_FALSE(predicted_for(p, t));
  EXPECT_EQ(prediction_text(p, t), "no prediction for this treatment");
}

// (0.45 - 0.41) / 0.41 = +9.756 %, by hand.
TEST(Live, RunDifferenceText) {
  EXPECT_EQ(run_difference_text(0.45, 0.41),
            "measured 0.450 kN/cm, predicted 0.410 kN/cm, difference +0.040 kN/cm (+9.8 %)");
  EXPECT_EQ(run_difference_text(0.45, std::nullopt),
            "measured 0.450 kN/cm, no prediction for this treatment");
  EXPECT_FALSE(difference_percent(0.1, 0.0));
}

TEST(CompareCommand, MismatchIsBadInputListingEachTreatment) {
  const auto dir = scratch("cli_mismatch");
  const auto predicted =
      thesis_predictions(dir, [](std::vector<std::string>& row) { return row[1] != "75"; });
  const auto r = run_process(DRAFTLAB_EXE, {"compare", "--measured", kThesis, "--predicted",
                                            predicted.string(), "--html", (dir / "report").string()});
  EXPECT_EQ(r.exit_status, 2);
  // 2 speeds x 3 depths at 75 deg have no prediction.
  EXPECT_NE(r.err.find("(6 treatments)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("speed 5 km/h, rake 75 deg, depth 40 cm (lines 25, 49, 73, 97)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "report" / "index.html")) << "nothing is written for bad input";
}

TEST(CompareCommand, MissingOptionIsBadInput) {
  const auto r = run_process(DRAFTLAB_EXE, {"compare", "--measured", kThesis, "--html", "/tmp/x"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("--predicted"), std::string::npos);
}

// Every PNG the command writes decodes, and is not blank: it holds the background and the
// plotted series' colours (Okabe-Ito, plot.hpp), which differ from it.
TEST(CompareCommand, WritesFiguresThatAreNotBlank) {
  const auto dir = scratch("cli_figures");
  const auto r =
      run_process(DRAFTLAB_EXE, {"compare", "--measured", kThesis, "--predicted",
                                 thesis_predictions(dir).string(), "--html", (dir / "report").string()});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("runs=96 treatments=24 traces=0 figures=11"), std::string::npos) << r.out;
  std::size_t pngs = 0;
  for (const auto& entry : fs::directory_iterator(dir / "report" / "figures")) {
    if (entry.path().extension() == ".svg") {
      EXPECT_GT(entry.file_size(), 1000u) << entry.path();
      continue;
    }
    ++pngs;
    QImage image(QString::fromStdString(entry.path().string()));
    ASSERT_FALSE(image.isNull()) << entry.path();
    const QRgb background = image.pixel(0, 0);
    EXPECT_EQ(background, qRgb(255, 255, 255)) << entry.path();
    std::size_t coloured = 0;  // saturated pixels: a series, not text, grid or frame (all grey)
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QColor c(image.pixel(x, y));
        if (c.hsvSaturation() > 100) ++coloured;
      }
    EXPECT_GT(coloured, 500u) << entry.path();
  }
  EXPECT_EQ(pngs, 11u);
}

// A model's prediction is one value per treatment, the same in every block: its ANOVA has no
// residual (error SS 0 but for rounding), and F = MS / ~0 came out near 1e31 with every term
// "significant". The report says it is an exact fit instead; the measured ANOVA keeps its F. The
// figures name the model (the predict file's model column) and carry the runs' SD as error bars.
TEST(CompareCommand, DeterministicPredictionsGetNoAnovaFAndFiguresNameTheModel) {
  const auto dir = scratch("exact_fit");
  const auto predicted = (dir / "mckyes.csv").string();
  auto p = run_process(DRAFTLAB_EXE, {"predict", "--model", "mckyes", "--treatments", kThesis, "--out", predicted});
  ASSERT_EQ(p.exit_status, 0) << p.err;
  const auto r = run_process(DRAFTLAB_EXE, {"compare", "--measured", kThesis, "--predicted", predicted, "--html",
                                            (dir / "report").string()});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(dir / "report" / "index.html");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("An exact fit: predicted_kN_per_cm has no residual variance"), std::string::npos);
  EXPECT_EQ(html.find("An exact fit: measured_kN_per_cm"), std::string::npos);
  EXPECT_NE(html.find("(model: mckyes)"), std::string::npos);
  std::size_t named = 0;
  // Counted in the visible captions (the same text is also each image's alt text).
  for (auto at = html.find("<figcaption"); at != std::string::npos; at = html.find("<figcaption", at + 1)) {
    const auto end = html.find("</figcaption>", at);
    if (html.substr(at, end - at).find("Predictions: mckyes. Error bars: +-1 SD") != std::string::npos) ++named;
  }
  EXPECT_EQ(named, 10u);  // every panel but the scatter (2 speeds + 4 rakes + 4 rakes)
}

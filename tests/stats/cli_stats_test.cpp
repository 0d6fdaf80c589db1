// `draftlab stats` end to end, as a user runs it. Expected numbers: the thesis tables and the
// oracle's R reproduction (tests/stats/reference/thesis/).
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "reference_csv.hpp"
#include "run_process.hpp"

using draftlab::testing::close;
using draftlab::testing::reference_path;
using draftlab::testing::ReferenceCsv;
using draftlab::testing::run_process;

namespace {

const std::string kThesis =
    std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "stats" / "scratch";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

QJsonObject read_json(const std::string& path) {
  QJsonParseError err;
  const auto text = slurp(path);
  const auto doc =
      QJsonDocument::fromJson(QByteArray(text.data(), static_cast<qsizetype>(text.size())), &err);
  EXPECT_EQ(err.error, QJsonParseError::NoError) << err.errorString().toStdString();
  return doc.object();
}

// The thesis CSV with each line passed through edit (line 1 is the header); edit returns
// the new line, or "" to drop the line.
std::string edited_thesis(const std::function<std::string(int, const std::string&)>& edit) {
  std::istringstream in(slurp(kThesis));
  std::string line, out;
  int no = 0;
  while (std::getline(in, line)) {
    auto e = edit(++no, line);
    if (!e.empty()) out += e + "\n";
  }
  return out;
}

}  // namespace

TEST(CliStats, ThesisJsonHasTheIssueLayoutAndRValues) {
  const auto json = scratch("thesis.json");
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", kThesis, "--json", json});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto o = read_json(json);
  EXPECT_EQ(o["n"].toInt(), 96);

  // Normality: 5 groups (block=1..4, all) for each of the two variables; oracle ks.csv.
  const auto normality = o["normality"].toArray();
  ASSERT_EQ(normality.size(), 10);
  const auto b1 = normality[0].toObject();
  EXPECT_EQ(b1["variable"].toString(), "measured_kN_per_cm");
  EXPECT_EQ(b1["group"].toString(), "block=1");
  EXPECT_EQ(normality[4].toObject()["group"].toString(), "all");
  const ReferenceCsv ks(reference_path("thesis/ks.csv"));
  EXPECT_TRUE(close(b1["d_negative"].toDouble(), ks.at(0, "negative"), 1e-12));
  EXPECT_TRUE(close(b1["z"].toDouble(), ks.at(0, "KS_Z"), 1e-12));
  EXPECT_NEAR(b1["p"].toDouble(), ks.at(0, "asymp_sig"), 1e-12);
  for (const char* k : {"n", "mean", "sd", "d_absolute", "d_positive"}) EXPECT_TRUE(b1.contains(k)) << k;

  // ANOVA: oracle anova_measured_kN_per_cm.csv; term order and names as the issue gives them.
  const auto measured = o["anova"].toObject()["measured_kN_per_cm"].toObject();
  const auto terms = measured["terms"].toArray();
  const char* names[] = {"block",      "speed",       "rake",       "depth",       "block:speed",
                         "block:rake", "block:depth", "speed:rake", "speed:depth", "rake:depth"};
  ASSERT_EQ(terms.size(), 10);
  const ReferenceCsv anova(reference_path("thesis/anova_measured_kN_per_cm.csv"));
  for (int i = 0; i < 10; ++i) {
    const auto t = terms[i].toObject();
    EXPECT_EQ(t["term"].toString().toStdString(), names[i]);
    EXPECT_TRUE(close(t["ss"].toDouble(), anova.at("source", names[i], "SS"), 1e-9)) << names[i];
    EXPECT_TRUE(close(t["f"].toDouble(), anova.at("source", names[i], "F"), 1e-9)) << names[i];
    EXPECT_EQ(t["df"].toInt(), anova.at("source", names[i], "df"));
  }
  EXPECT_TRUE(measured["error"].toObject()["f"].isNull());
  EXPECT_TRUE(measured["error"].toObject()["p"].isNull());
  EXPECT_TRUE(measured["total"].toObject()["ms"].isNull());
  EXPECT_TRUE(measured["corrected_total"].toObject()["f"].isNull());
  EXPECT_TRUE(
      close(measured["intercept"].toObject()["ss"].toDouble(), anova.at("source", "Intercept", "SS"), 1e-9));
  EXPECT_TRUE(close(measured["corrected_model"].toObject()["f"].toDouble(),
                    anova.at("source", "Corrected Model", "F"), 1e-9));
  EXPECT_NEAR(measured["r2_uncorrected"].toDouble(), 0.996947498254167,
              1e-12);  // anova_R2_measured_kN_per_cm.csv
  EXPECT_NEAR(measured["r2"].toDouble(), 0.991048766932586, 1e-12);
  EXPECT_TRUE(o["anova"].toObject().contains("predicted_kN_per_cm"));

  // Paired t and regression: oracle paired_t.csv and regression.csv.
  const auto pt = o["paired_t"].toObject();
  EXPECT_EQ(pt["n"].toInt(), 96);
  EXPECT_EQ(pt["df"].toInt(), 95);
  EXPECT_TRUE(close(pt["t"].toDouble(), 0.6133902164946, 1e-9));
  EXPECT_TRUE(close(pt["ci_lower"].toDouble(), -0.0139782632462212, 1e-9));
  const auto reg = o["regression"].toObject();
  EXPECT_TRUE(close(reg["r2"].toDouble(), 0.986280133735021, 1e-9));
  EXPECT_TRUE(close(reg["slope"].toDouble(), 1.0166035172314, 1e-9));
  for (const char* k : {"intercept", "se_intercept", "se_slope", "r2_adj", "sigma", "f", "p"})
    EXPECT_TRUE(reg.contains(k)) << k;
}

TEST(CliStats, TextTablesShowThePrintedThesisFigures) {
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", kThesis});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  // Table 5.3 block 1 (Z 1.218, p .103), Table 5.4 (block F 4.930, Model 197.962, R^2 .997),
  // Table 5.12 (depth F 17241.081), Table 5.13 (t .613), regression R^2 .986.
  for (const char* s :
       {"1.218", ".103", "4.930", "197.962", "R Squared = .997", "17241.081", ".613", ".986",
        "Tests of Between-Subjects Effects", "One-Sample Kolmogorov-Smirnov Test", "block*depth"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(CliStats, WithoutPredictedColumnPairedTAndRegressionAreNullNotInvented) {
  const auto csv = scratch("measured_only.csv");
  write(csv, edited_thesis([](int, const std::string& l) { return l.substr(0, l.rfind(',')); }));
  const auto json = scratch("measured_only.json");
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", csv, "--json", json});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto o = read_json(json);
  EXPECT_TRUE(o["paired_t"].isNull());
  EXPECT_TRUE(o["regression"].isNull());
  EXPECT_EQ(o["normality"].toArray().size(), 5);
  EXPECT_FALSE(o["anova"].toObject().contains("predicted_kN_per_cm"));
  EXPECT_NE(r.out.find("Paired t-test: not available (the CSV has no predicted_kN_per_cm column)"),
            std::string::npos);
  EXPECT_NE(r.out.find("Regression of measured on predicted: not available"), std::string::npos);
}

TEST(CliStats, TermsOptionChoosesTheModel) {
  const auto json = scratch("terms.json");
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", kThesis, "--json", json, "--terms",
                                            "depth:rake,speed,block,rake,depth"});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto terms = read_json(json)["anova"].toObject()["measured_kN_per_cm"].toObject()["terms"].toArray();
  ASSERT_EQ(terms.size(), 5);
  EXPECT_EQ(terms[0].toObject()["term"].toString(), "rake:depth");  // factors put in design order
  EXPECT_EQ(terms[1].toObject()["term"].toString(), "speed");
}

TEST(CliStats, MissingColumnIsBadInputNamingIt) {
  const auto csv = scratch("no_depth.csv");
  write(csv, edited_thesis([](int, const std::string& l) {
          // drop the 4th field (depth_cm)
          std::string out;
          std::istringstream f(l);
          std::string cell;
          for (int i = 0; std::getline(f, cell, ','); ++i)
            if (i != 3) out += (out.empty() ? "" : ",") + cell;
          return out;
        }));
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", csv});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("depth_cm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no_depth.csv"), std::string::npos) << r.err;
}

TEST(CliStats, NonNumericCellIsBadInputNamingColumnAndLine) {
  const auto csv = scratch("bad_cell.csv");
  write(csv, edited_thesis([](int no, const std::string& l) { return no == 7 ? "1,3,45,40,lots,1.40" : l; }));
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", csv});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("bad_cell.csv:7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("measured_kN_per_cm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lots"), std::string::npos) << r.err;
}

TEST(CliStats, FactorWithOneLevelIsBadInputNamingColumnAndLine) {
  const auto csv = scratch("one_block.csv");
  // Keep block 1 only (the first 24 runs: lines 2-25).
  write(csv, edited_thesis([](int no, const std::string& l) { return no <= 25 ? l : std::string(); }));
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", csv});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("one_block.csv:2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'block'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("single level"), std::string::npos) << r.err;
  // Without block in the model the same file is fine.
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"stats", "--csv", csv, "--terms", "speed*rake*depth"}).exit_status, 0);
}

TEST(CliStats, EmptyCellIsBadInputNamingTheTerm) {
  const auto csv = scratch("empty_cell.csv");
  // Drop every block-2 run at 5 km/h: block:speed has an empty cell.
  write(csv, edited_thesis([](int no, const std::string& l) {
          return no > 1 && l.rfind("2,5,", 0) == 0 ? std::string() : l;
        }));
  const auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", csv});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("block:speed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("block=2, speed=5"), std::string::npos) << r.err;
}

TEST(CliStats, UnknownTermAndMissingCsvAreBadInput) {
  auto r = run_process(DRAFTLAB_EXE, {"stats", "--csv", kThesis, "--terms", "block,soil"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("soil"), std::string::npos) << r.err;
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"stats"}).exit_status, 2);
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"stats", "--csv", scratch("does_not_exist.csv")}).exit_status, 2);
}

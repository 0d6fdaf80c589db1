// The loop closed on the DEM itself at the `check` preset: "measured" is the DEM's own draft x 2
// (a stronger field) with one effect put in that the loop is not told of (a layer bonded 5 times
// as strongly below 10 cm; the tine 4 cm short of its nominal 16 cm), times (1 + 0.02 z) for fixed
// standard-normal draws z, over 4 blocks x 2 replicates. `loop --model dem` must name the effect on
// the plain DEM's table, re-simulate the DEM with it, and bring the error below the error before.
// Sources: the effects and their sizes are this test's own inputs; the 3-se tolerance is the fit's.
// Measured at check with one thread (bench/loop/dem_layer_loop.sh, docs/studies
// 2026-12-25-loop-on-dem-check.md): the layer fits at 10.15 +- 0.26 cm.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <map>
#include <string>

#include "draftlab/core/csv.hpp"
#include "child.hpp"
#include "run_process.hpp"
#include "scratch.hpp"

using draftlab::testing::run_process;
using draftlab::testing::slurp_file;
namespace fs = std::filesystem;

namespace {

// The soil bin tests' cache: the bed checkpoint is shared (hence the dem_bed resource lock).
const fs::path kCache = fs::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "dem_cache";

std::string scratch(const std::string& name, const std::string& content) {
  return draftlab::testing::scratch_file("loop_on_dem_sim", name, content);
}

// Fixed standard-normal draws (as bench/loop/dem_layer_loop.sh).
const double kZ[] = {0.31, -1.20, 0.85, -0.42, 1.57, -0.66, 0.08, 1.02, -1.49, 0.44, -0.15, 0.93,
                     -0.77, 0.26, 1.31, -0.58, 0.12, -0.91, 0.67, -0.33, 1.12, -1.05, 0.49, -0.21,
                     0.73, -0.64, 0.18, 1.44, -0.87, 0.36, -1.33, 0.95, -0.07, 0.58, -0.49, 1.21,
                     -0.28, 0.81, -1.12, 0.04, 0.62, -0.71, 0.29, -0.95, 1.06, -0.38, 0.15, -0.55};

std::vector<std::string> dem_options() {
  return {"--model", "dem", "--fidelity", "check", "--threads", "1", "--cache", kCache.string()};
}

// predict --model dem on a sheet (rake, depth) at 5 km/h; the specific draft per (rake, depth).
std::map<std::pair<int, int>, double> predict(const std::string& name, const std::vector<std::pair<int, int>>& sheet,
                                              const std::vector<std::string>& extra = {}) {
  std::string text = "block,speed_kph,rake_deg,depth_cm\n";
  for (const auto& [rake, depth] : sheet) text += "1,5," + std::to_string(rake) + "," + std::to_string(depth) + "\n";
  const std::string out = scratch(name + ".csv", "");
  auto args = dem_options();
  args.insert(args.begin(), "predict");
  for (const auto& a : {std::string("--treatments"), scratch(name + "_sheet.csv", text), std::string("--out"), out})
    args.push_back(a);
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_process(DRAFTLAB_EXE, args);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  const auto table = draftlab::csv::read_file(out);
  std::map<std::pair<int, int>, double> draft;
  for (const auto& row : table.rows)
    draft[{std::stoi(row.at(table.require_column("rake_deg"))), std::stoi(row.at(table.require_column("depth_cm")))}] =
        std::stod(row.at(table.require_column("predicted_kN_per_cm")));
  return draft;
}

QJsonObject loop(const std::string& name, const std::string& measured, std::string* text) {
  const std::string json = scratch(name + ".json", "");
  auto args = dem_options();
  args.insert(args.begin(), "loop");
  for (const auto& a : {std::string("--measured"), scratch(name + "_measured.csv", measured), std::string("--json"), json})
    args.push_back(a);
  const auto r = run_process(DRAFTLAB_EXE, args);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  *text = r.out;
  return QJsonDocument::fromJson(QByteArray::fromStdString(slurp_file(json))).object();
}

double rmse(const QJsonObject& o, const char* stage) { return o[stage].toObject()["rmse"].toDouble(); }

}  // namespace

TEST(LoopOnDemSim, NamesALayerPutIntoTheDemAndSimulatesIt) {
  const std::vector<std::pair<int, int>> sheet = {{45, 8}, {45, 12}, {45, 16}, {60, 8}, {60, 12}, {60, 16}};
  predict("plain", sheet);  // the loop's table, into the cache
  const auto field = predict("layered", sheet, {"--layer-depth-cm", "10", "--layer-strength-ratio", "5"});
  std::string measured = "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm\n";
  int n = 0;
  for (int b = 1; b <= 4; ++b)
    for (int r = 0; r < 2; ++r)
      for (const auto& t : sheet)
        measured += std::to_string(b) + ",5," + std::to_string(t.first) + "," + std::to_string(t.second) + "," +
                    std::to_string(2 * field.at(t) * (1 + 0.02 * kZ[n++ % 48])) + "\n";
  std::string text;
  const QJsonObject o = loop("layer", measured, &text);
  const QJsonArray effects = o["effects"].toArray();
  ASSERT_EQ(effects.size(), 1) << text;
  const QJsonObject layer = effects[0].toObject();
  EXPECT_EQ(layer["name"].toString().toStdString(), "soil_layer") << text;
  const QJsonObject value = layer["parameters"].toObject(), se = layer["standard_errors"].toObject();
  EXPECT_NEAR(value["depth_cm"].toDouble(), 10.0, 3 * se["depth_cm"].toDouble()) << text;
  EXPECT_GT(value["strength_ratio"].toDouble(), 1.0) << text;  // stronger below, as put in
  const QJsonObject sim = o["simulated"].toObject();
  ASSERT_TRUE(sim.contains("rmse")) << text;
  EXPECT_LT(sim["rmse"].toDouble(), rmse(o, "before")) << text;
}

TEST(LoopOnDemSim, NamesAnAttainedDepthAndSimulatesTheTineAtIt) {
  // The tine ran 4 cm short at 16 cm nominal (12 cm attained); the loop is told the attained
  // depths, not that they are true. Its table holds the nominal depths; 12 cm is the field's.
  const auto dem = predict("attained", {{45, 8}, {45, 12}, {45, 16}, {60, 8}, {60, 12}, {60, 16}});
  std::string measured = "block,speed_kph,rake_deg,depth_cm,attained_depth_cm,measured_kN_per_cm\n";
  int n = 0;
  for (int b = 1; b <= 4; ++b)
    for (int r = 0; r < 2; ++r)
      for (int rake : {45, 60}) {
        measured += std::to_string(b) + ",5," + std::to_string(rake) + ",8,8," +
                    std::to_string(2 * dem.at({rake, 8}) * (1 + 0.02 * kZ[n++])) + "\n";
        measured += std::to_string(b) + ",5," + std::to_string(rake) + ",16,12," +
                    std::to_string(2 * dem.at({rake, 12}) * (1 + 0.02 * kZ[n++])) + "\n";
      }
  std::string text;
  const QJsonObject o = loop("attained", measured, &text);
  const QJsonArray effects = o["effects"].toArray();
  ASSERT_GE(effects.size(), 1) << text;
  const QJsonObject first = effects[0].toObject();
  EXPECT_EQ(first["name"].toString().toStdString(), "attained_depth") << text;
  const double f = first["parameters"].toObject()["shortfall_fraction"].toDouble();
  EXPECT_GT(f, 0.0) << text;   // short of nominal, as put in
  EXPECT_LE(f, 1.0) << text;   // never deeper than nominal, nor shorter than the attained depth
  const QJsonObject sim = o["simulated"].toObject();
  ASSERT_TRUE(sim.contains("rmse")) << text;
  EXPECT_LT(sim["rmse"].toDouble(), rmse(o, "calibrated")) << text;
}

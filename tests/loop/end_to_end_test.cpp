// The closed loop end to end, as a user meets it: msi-sim profiles whose per-run truth is an
// analytical model's prediction plus one effect the loop is not told of (with per-run noise,
// two outlying runs, reading noise and a rolling run), captured, replayed into a store,
// exported as the measured dataset, and given to `draftlab loop --model`.
//
// Sources: the truths are the models of analysis/models at a field soil other than the
// declared one plus the effect's definition (effect.hpp); the tolerances are the loop's own
// standard errors (3 se).
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "draftlab/models/registry.hpp"
#include "run_process.hpp"
#include "synthetic.hpp"

namespace {

using draftlab::Soil;
using draftlab::loop::testing::DesignRun;
using draftlab::testing::run_process;
namespace fs = std::filesystem;

constexpr double kRollingKN = 1.07;  // thesis Table 5.2's mean rolling resistance
constexpr double kWidthCm = 5.0;

// The soil the field really had; the models are given the thesis's declared soil (Soil{}).
Soil field_soil() {
  Soil s;
  s.cohesion_kPa = 10.0;
  s.friction_angle_deg = 16.0;
  return s;
}

struct Pipeline {
  fs::path dir;
  QJsonObject json;
  std::string out;
};

// Profile -> msi-sim -> replay -> export -> loop.
Pipeline run_pipeline(const std::string& name, const std::vector<DesignRun>& design,
                      const std::function<double(const DesignRun&)>& truth_kN_per_cm, double sigma_kN_per_cm,
                      const std::string& model) {
  Pipeline p;
  p.dir = fs::temp_directory_path() / ("draftlab-loop-e2e-" + name);
  fs::remove_all(p.dir);
  fs::create_directories(p.dir);
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::ostringstream profile;
  profile << R"({"rate_hz": 10, "format": "string1", "unit": "kN", "decimals": 3, "seed": 3,
    "start_utc": "2026-03-01T08:00:00Z", "gap_s": 20, "runs": [
    {"kind": "rolling", "duration_s": 6, "truth": {"steady_kN": 1.07, "noise_sd_kN": 0.02}})";
  for (std::size_t i = 0; i < design.size(); ++i) {
    const auto& r = design[i];
    double specific = truth_kN_per_cm(r) + sigma_kN_per_cm * gauss(rng);
    if (i == 7 || i == 61) specific += 10.0 * sigma_kN_per_cm;  // two outlying runs
    profile << ",\n    {\"block\": " << r.treatment.block << ", \"speed_kph\": " << r.treatment.speed_kph
            << ", \"rake_deg\": " << r.treatment.rake_deg << ", \"depth_cm\": " << r.treatment.depth_cm
            << ", \"duration_s\": 3, \"extra\": {\"attained_depth_cm\": " << r.attained_depth_cm
            << ", \"run_order\": " << r.run_order << "}, \"truth\": {\"steady_kN\": "
            << specific * kWidthCm + kRollingKN << ", \"noise_sd_kN\": 0.03}}";
  }
  profile << "]}\n";
  std::ofstream(p.dir / "profile.json") << profile.str();
  auto r = run_process(MSI_SIM_EXE, {"--profile", (p.dir / "profile.json").string(), "--out", (p.dir / "cap").string()});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  r = run_process(DRAFTLAB_EXE, {"replay", "--db", (p.dir / "store.db").string(), "--manifest",
                                 (p.dir / "cap" / "manifest.csv").string()});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  r = run_process(DRAFTLAB_EXE, {"export", "--db", (p.dir / "store.db").string(), "--csv", (p.dir / "measured.csv").string()});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  r = run_process(DRAFTLAB_EXE, {"loop", "--measured", (p.dir / "measured.csv").string(), "--model", model, "--json",
                                 (p.dir / "loop.json").string(), "--html", (p.dir / "html").string()});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  p.out = r.out;
  std::ifstream in(p.dir / "loop.json");
  std::stringstream ss;
  ss << in.rdbuf();
  p.json = QJsonDocument::fromJson(QByteArray::fromStdString(ss.str())).object();
  return p;
}

double specific(const draftlab::DraftModel& m, draftlab::Treatment t, const Soil& s, std::optional<double> depth = {}) {
  t.attained_depth_cm = depth;
  return m.predict(t, s).draft_kN / t.width_cm;
}

// The single effect found, its parameter within 3 standard errors of the truth, the
// cross-validated error well below the calibrated model's.
void expect_found(const Pipeline& p, const std::string& effect, const std::string& parameter, double truth,
                  double cv_ratio) {
  std::printf("%s", p.out.c_str());
  const auto effects = p.json["effects"].toArray();
  ASSERT_EQ(effects.size(), 1) << p.out;
  const auto e = effects[0].toObject();
  EXPECT_EQ(e["name"].toString().toStdString(), effect);
  const double value = e["parameters"].toObject()[QString::fromStdString(parameter)].toDouble();
  const double se = e["standard_errors"].toObject()[QString::fromStdString(parameter)].toDouble();
  EXPECT_GT(se, 0.0);
  EXPECT_NEAR(value, truth, 3.0 * se);
  const double before = p.json["calibrated"].toObject()["cv_rmse"].toDouble();
  const double after = p.json["after"].toObject()["cv_rmse"].toDouble();
  EXPECT_LT(after, cv_ratio * before);
  EXPECT_LT(after, p.json["before"].toObject()["cv_rmse"].toDouble());
  EXPECT_TRUE(fs::exists(p.dir / "html" / "index.html"));
}

TEST(LoopEndToEnd, McKyesWithUndeclaredAttainedDepthOnFiveDepthLevels) {
  const auto model = draftlab::models::make_model("mckyes");
  draftlab::loop::testing::Design d;  // 4 blocks x 2 speeds x 4 rakes x 5 depths (10-40 cm)
  auto design = draftlab::loop::testing::make_design(d);
  for (auto& r : design)
    if (r.treatment.rake_deg >= 60 && r.treatment.depth_cm >= 20) r.attained_depth_cm = r.treatment.depth_cm - 5.0;
  const auto p = run_pipeline("attained", design, [&](const DesignRun& r) {
    return specific(*model, r.treatment, field_soil(), r.attained_depth_cm);
  }, 0.01, "mckyes");
  expect_found(p, "attained_depth", "shortfall_fraction", 1.0, 0.6);
}

TEST(LoopEndToEnd, GodwinWithUndeclaredInstrumentDriftOnThreeSpeedsAndThreeBlocks) {
  const auto model = draftlab::models::make_model("godwin");
  draftlab::loop::testing::Design d;
  d.blocks = {1, 2, 3};
  d.speeds_kph = {2, 4, 6};
  d.depths_cm = {15, 25, 40};
  const auto p = run_pipeline("drift", draftlab::loop::testing::make_design(d), [&](const DesignRun& r) {
    return specific(*model, r.treatment, field_soil()) + 0.0015 * (r.run_order - 1);
  }, 0.01, "godwin");
  expect_found(p, "instrument_drift", "drift_kN_per_cm_per_run", 0.0015, 0.6);
}

TEST(LoopEndToEnd, McKyesWithUndeclaredHardpanOnFiveDepthLevels) {
  const auto model = draftlab::models::make_model("mckyes");
  const Soil s = field_soil(), hard = draftlab::loop::testing::scaled(s, 1.8);
  const double z = 22.0;
  const auto p = run_pipeline("layer", draftlab::loop::testing::make_design({}), [&](const DesignRun& r) {
    if (r.treatment.depth_cm <= z) return specific(*model, r.treatment, s);
    return specific(*model, r.treatment, s, z) + specific(*model, r.treatment, hard) - specific(*model, r.treatment, hard, z);
  }, 0.01, "mckyes");
  expect_found(p, "soil_layer", "strength_ratio", 1.8, 0.6);
  const auto e = p.json["effects"].toArray()[0].toObject();
  EXPECT_NEAR(e["parameters"].toObject()["depth_cm"].toDouble(), z, 3.0 * e["standard_errors"].toObject()["depth_cm"].toDouble());
}

// The three effects below mirror loop_test.cpp's library-level truths, now through the binaries.
TEST(LoopEndToEnd, McKyesWithUndeclaredSpatialStrengthGradient) {
  const auto model = draftlab::models::make_model("mckyes");
  const double per_block = 0.15;  // strength +15 % per block along the field
  const auto p = run_pipeline("spatial", draftlab::loop::testing::make_design({}), [&](const DesignRun& r) {
    return specific(*model, r.treatment,
                    draftlab::loop::testing::scaled(field_soil(), 1.0 + per_block * (r.treatment.block - 2.5)));
  }, 0.01, "mckyes");
  expect_found(p, "spatial_strength", "gradient_per_block", per_block, 0.7);
}

TEST(LoopEndToEnd, McKyesWithUndeclaredToolAdhesion) {
  const auto model = draftlab::models::make_model("mckyes");
  Soil s = field_soil();
  s.adhesion_kPa = 80.0;
  const auto p = run_pipeline("adhesion", draftlab::loop::testing::make_design({}), [&](const DesignRun& r) {
    return specific(*model, r.treatment, s);
  }, 0.01, "mckyes");
  expect_found(p, "tool_adhesion", "adhesion_kPa", 80.0, 0.7);
}

TEST(LoopEndToEnd, McKyesWithUndeclaredSpeedInertiaOnThreeSpeeds) {
  const auto model = draftlab::models::make_model("mckyes");
  draftlab::loop::testing::Design d;
  d.speeds_kph = {2, 4, 6};
  d.depths_cm = {15, 25, 40};
  const double factor = 30.0;
  const auto p = run_pipeline("inertia", draftlab::loop::testing::make_design(d), [&](const DesignRun& r) {
    const double v = r.treatment.speed_kph / 3.6;
    // f rho v^2 d per unit width, N/m -> kN/cm (effect.hpp), as in loop_test.cpp.
    return specific(*model, r.treatment, field_soil()) +
           factor * field_soil().bulk_density_kg_per_m3 * v * v * r.treatment.depth_cm / 100.0 / 1.0e5;
  }, 0.01, "mckyes");
  expect_found(p, "speed_inertia", "inertia_factor", factor, 0.7);
}

}  // namespace

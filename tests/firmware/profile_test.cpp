#include <gtest/gtest.h>

#include "draftlab/core/error.hpp"
#include "draftlab/firmware/profile.hpp"

using namespace draftlab;

namespace {

const char* kGood = R"({
  "rate_hz": 5, "format": "sma", "unit": "lb", "seed": 3, "start_utc": "2026-03-01T08:00:00Z", "gap_s": 10,
  "faults": {"garbage_rate_hz": 0.2},
  "runs": [
    {"kind": "rolling", "duration_s": 10, "truth": {"steady_kN": 1.07}},
    {"block": 2, "speed_kph": 5, "rake_deg": 60, "depth_cm": 40, "duration_s": 20,
     "extra": {"attained_depth_cm": 37.5, "soil_moisture_pct": 18},
     "truth": {"steady_kN": 9.5, "noise_sd_kN": 0.3}, "faults": {"stray_ff": true}}
  ]})";

std::string error_of(const std::string& json) {
  try {
    firmware::parse_profile(json, "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Profile, ReadsRunsTruthFaultsAndExtras) {
  auto p = firmware::parse_profile(kGood, "p.json");
  EXPECT_EQ(p.rate_hz, 5);
  EXPECT_EQ(p.format, "sma");
  EXPECT_EQ(p.unit, msi::Unit::lb);
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_EQ(p.runs[0].kind, "rolling");
  EXPECT_EQ(p.runs[1].depth_cm, 40);
  EXPECT_EQ(p.runs[1].truth.noise_sd_kN, 0.3);
  // Per-run faults start from the profile's.
  ASSERT_TRUE(p.runs[1].faults.has_value());
  EXPECT_TRUE(p.runs[1].faults->stray_ff);
  EXPECT_EQ(p.runs[1].faults->garbage_rate_hz, 0.2);
  EXPECT_EQ(p.extra_columns(), std::vector<std::string>({"attained_depth_cm", "soil_moisture_pct"}));
  // 2026-03-01T08:00:00Z = 1772352000 s; the second run starts after the first (10 s) and the gap (10 s).
  EXPECT_EQ(p.run_start_s(1), 1772352000.0 + 20.0);
}

TEST(Profile, UnknownFieldIsNamedWithItsPath) {
  std::string json = kGood;
  json.replace(json.find("noise_sd_kN"), 11, "noise_kN");
  EXPECT_NE(error_of(json).find("runs[1].truth.noise_kN"), std::string::npos) << error_of(json);
}

TEST(Profile, MissingTreatmentOrTruthIsAnError) {
  EXPECT_NE(error_of(R"({"runs": [{"block": 1, "speed_kph": 3, "rake_deg": 30, "truth": {"steady_kN": 2}}]})")
                .find("runs[0].depth_cm"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"runs": [{"kind": "rolling"}]})").find("runs[0].truth"), std::string::npos);
  EXPECT_NE(error_of(R"({"runs": []})").find("runs"), std::string::npos);
}

TEST(Profile, JsonSyntaxErrorNamesTheLine) {
  EXPECT_NE(error_of("{\n  \"rate_hz\": 5,\n  oops\n}").find("p.json:3"), std::string::npos)
      << error_of("{\n  \"rate_hz\": 5,\n  oops\n}");
}

TEST(Profile, FaultNamesFromTheCommandLine) {
  auto f = firmware::faults_from_names("silence,garbage,stray-ff,split,frozen");
  EXPECT_EQ(f.silence.size(), 1u);
  EXPECT_EQ(f.frozen.size(), 1u);
  EXPECT_GT(f.garbage_rate_hz, 0);
  EXPECT_TRUE(f.stray_ff && f.split_writes);
  EXPECT_THROW(firmware::faults_from_names("lightning"), InputError);
}

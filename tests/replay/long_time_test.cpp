// A time with an absurdly long fraction is bad input like any other: a short message naming the
// file, line and field, exit status 2, nothing stored. It used to crash replay and msi-sim (a
// recursive regex overflowed the stack over 100,000 digits; issue 21).
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "run_process.hpp"

using draftlab::testing::run_process;
using namespace replay_test;
namespace fs = std::filesystem;

namespace {

const std::string kLongTime = "2026-03-01T08:00:00." + std::string(100000, '7') + "Z";
const char* kCapture = "   0.00 kN GROSS\r\n   1.10 kN GROSS\r\n";

}  // namespace

TEST(LongTime, ReplayRefusesAManifestTimeWithAHundredThousandDigitFraction) {
  auto dir = fresh_dir("long_time_manifest");
  write(dir / "r.cap", kCapture);
  write(dir / "manifest.csv", "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc\n"
                              "r.cap,rolling,,,,,5," + kLongTime + "\n");
  auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", (dir / "store.db").string(), "--manifest",
                                      (dir / "manifest.csv").string()});
  EXPECT_EQ(r.exit_status, 2) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("manifest.csv:2: field 'started_at_utc'"), std::string::npos) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("(100021 characters) is not an ISO 8601 UTC time"), std::string::npos) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u);
  EXPECT_FALSE(fs::exists(dir / "store.db"));
}

TEST(LongTime, ReplayRefusesASidecarTimeWithAHundredThousandDigitFraction) {
  auto dir = fresh_dir("long_time_sidecar");
  write(dir / "r.cap", kCapture);
  write(dir / "r.times.csv", "offset,received_at_utc\n0,2026-03-01T08:00:00Z\n18," + kLongTime + "\n");
  write(dir / "manifest.csv", "file,kind,block,speed_kph,rake_deg,depth_cm\nr.cap,rolling,,,,\n");
  auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", (dir / "store.db").string(), "--manifest",
                                      (dir / "manifest.csv").string()});
  EXPECT_EQ(r.exit_status, 2) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("r.times.csv:3: field 'received_at_utc'"), std::string::npos) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u);
  EXPECT_FALSE(fs::exists(dir / "store.db"));
}

TEST(LongTime, MsiSimRefusesAProfileStartWithAHundredThousandDigitFraction) {
  auto dir = fresh_dir("long_time_profile");
  write(dir / "profile.json", R"({"start_utc": ")" + kLongTime +
                                  R"(", "runs": [{"kind": "rolling", "duration_s": 1, "truth": {"steady_kN": 1.07}}]})");
  auto r = run_process(MSI_SIM_EXE, {"--profile", (dir / "profile.json").string(), "--out", (dir / "cap").string()});
  EXPECT_EQ(r.exit_status, 2) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("start_utc"), std::string::npos) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("ISO 8601 UTC time"), std::string::npos) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u);
  EXPECT_FALSE(fs::exists(dir / "cap" / "manifest.csv"));
}

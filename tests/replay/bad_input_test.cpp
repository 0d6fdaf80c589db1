// Bad manifests: a clear error naming file, line and field, exit status 2, and the store
// left exactly as it was (issue 3, bad input).
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "run_process.hpp"

using draftlab::testing::run_process;
using namespace replay_test;
namespace fs = std::filesystem;

namespace {

const char* kCapture = "   0.00 kN GROSS\r\n   1.10 kN GROSS\r\n   1.05 kN GROSS\r\n";

struct Case {
  const char* name;
  std::string manifest;
  std::string expect_in_error;  // file:line and the field
};

class BadManifest : public ::testing::TestWithParam<Case> {};

std::string db_bytes(const fs::path& db) {
  std::string all;
  for (const char* suffix : {"", "-wal"})
    if (fs::exists(db.string() + suffix)) all += slurp(db.string() + suffix);
  return all;
}

}  // namespace

TEST_P(BadManifest, IsRefusedNamingFileLineAndFieldAndTheStoreIsUnchanged) {
  const auto& c = GetParam();
  auto dir = fresh_dir(std::string("bad_") + c.name);
  write(dir / "good.cap", kCapture);
  write(dir / "good.csv",
        "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc\n"
        "good.cap,rolling,,,,,5,2026-03-01T08:00:00Z\n");
  const auto db = dir / "store.db";
  auto ok = run_process(DRAFTLAB_EXE, {"replay", "--db", db.string(), "--manifest", (dir / "good.csv").string()});
  ASSERT_EQ(ok.exit_status, 0) << ok.err;
  const auto before = db_bytes(db);

  write(dir / "manifest.csv", c.manifest);
  auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", db.string(), "--manifest", (dir / "manifest.csv").string()});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "manifest.csv").string() + ":" + c.expect_in_error), std::string::npos) << r.err;
  EXPECT_EQ(db_bytes(db), before);
}

INSTANTIATE_TEST_SUITE_P(
    Replay, BadManifest,
    ::testing::Values(
        Case{"missing_file",
             "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc\n"
             "good.cap,rolling,,,,,5,2026-03-01T08:00:00Z\n"
             "absent.cap,run,1,3,30,15,5,2026-03-01T08:01:00Z\n",
             "3: field 'file'"},
        Case{"unknown_column",
             "file,kind,block,speed_kph,rake_deg,depth_cm,widht_cm,started_at_utc\n"
             "good.cap,run,1,3,30,15,5,2026-03-01T08:01:00Z\n",
             "1: field 'widht_cm'"},
        Case{"negative_depth",
             "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc\n"
             "good.cap,rolling,,,,,5,2026-03-01T08:00:00Z\n"
             "good.cap,run,1,3,30,-15,5,2026-03-01T08:01:00Z\n",
             "3: field 'depth_cm'"},
        Case{"non_numeric_speed",
             "# a comment line before the header\n"
             "file,kind,block,speed_kph,rake_deg,depth_cm,width_cm,started_at_utc\n"
             "good.cap,run,1,fast,30,15,5,2026-03-01T08:01:00Z\n",
             "3: field 'speed_kph'"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(ReplayBadInput, BadManifestCreatesNoStore) {
  auto dir = fresh_dir("no_store");
  write(dir / "manifest.csv", "file,kind,block,speed_kph,rake_deg,depth_cm\nabsent.cap,rolling,,,,\n");
  auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", (dir / "store.db").string(), "--manifest",
                                      (dir / "manifest.csv").string()});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_FALSE(fs::exists(dir / "store.db"));
}

TEST(ReplayBadInput, MalformedSidecarIsNamed) {
  auto dir = fresh_dir("sidecar");
  write(dir / "r.cap", kCapture);
  write(dir / "r.times.csv", "offset,received_at_utc\n0,2026-03-01T08:00:00Z\n18,yesterday\n");
  write(dir / "manifest.csv", "file,kind,block,speed_kph,rake_deg,depth_cm\nr.cap,rolling,,,,\n");
  auto r = run_process(DRAFTLAB_EXE, {"replay", "--db", (dir / "store.db").string(), "--manifest",
                                      (dir / "manifest.csv").string()});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("r.times.csv:3: field 'received_at_utc'"), std::string::npos) << r.err;
}

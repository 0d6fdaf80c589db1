// `mpirun -np 2 draftlab predict --model dem` end to end on a small study at the `check` preset
// (one small bed, the suite's): the two ranks' CSV is byte for byte the one rank's, and a
// study whose rank is killed mid-treatment is completed by a rerun that simulates only what the
// killed run had not stored. The calibrations' shared runs likewise (repose --grid, soil's
// screen). Built only with -DDRAFTLAB_MPI=ON.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "child.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;
using draftlab::testing::Child;
using draftlab::testing::run_process;
using draftlab::testing::slurp_file;

namespace {

const fs::path kScratch = fs::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "dist_mpi";
// The DEM tests' cache (tests/scenario): its `check` bed is made once for the suite.
const fs::path kSuiteCache = fs::path(DRAFTLAB_BINARY_DIR) / "test_scratch" / "dem_cache";
constexpr const char* kFidelity = "check";

// Two distinct treatments, one in two blocks (its row served twice): job 0 (rank 0's) a short
// pass at 15 km/h, job 1 (rank 1's) 2.5 times as long at 6 km/h, so that rank 1 is mid-pass when
// rank 0's result is stored. Each pass costs seconds at `check`; the bed about a minute.
const char* kSheet = "block,speed_kph,rake_deg,depth_cm\n1,15,45,10\n1,6,45,10\n2,15,45,10\n";

std::vector<std::string> predict_args(const fs::path& cache, const fs::path& out) {
  return {"predict", "--model", "dem", "--fidelity", kFidelity, "--treatments", (kScratch / "sheet.csv").string(),
          "--cache", cache.string(), "--out", out.string(), "--threads", "1"};
}

std::vector<std::string> mpirun(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> a = {"-np", std::to_string(ranks), "--oversubscribe", DRAFTLAB_EXE};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

// Result entries are the cache's .txt files whose key names a speed; a bed's entry names "bed".
bool is_result(const fs::path& p) {
  return p.extension() == ".txt" && slurp_file(p.string()).find("\nspeed_kph=") != std::string::npos;
}

int results_in(const fs::path& cache) {
  int n = 0;
  if (fs::exists(cache))
    for (const auto& e : fs::directory_iterator(cache)) n += is_result(e.path()) ? 1 : 0;
  return n;
}

// A second cache holding the first's bed (its checkpoint and entry) and none of its results:
// the engine is deterministic and a bed read back runs as the bed that wrote it (cli_dem_sim's
// check), so the runs below compute their own passes on the bed one rank made.
void copy_bed(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from)) {
    const auto& p = e.path();
    const bool bed = p.extension() == ".dlckpt" ||
                     (p.extension() == ".txt" && slurp_file(p.string()).rfind("bed=", 0) == 0);
    if (bed) fs::copy_file(p, to / p.filename());
  }
}

// The ranks mpirun started: its children named draftlab.
std::vector<pid_t> ranks_of(pid_t launcher) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::ifstream stat(e.path() / "stat");
    std::string pid, comm, state, ppid;
    if (!(stat >> pid >> comm >> state >> ppid)) continue;
    if (comm == "(draftlab)" && ppid == std::to_string(launcher)) out.push_back(std::stoi(pid));
  }
  return out;
}

class MpiPredict : public ::testing::Test {
 protected:
  void SetUp() override {
    // Open MPI refuses root without these (a container's or CI's user).
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    fs::create_directories(kScratch);
    std::ofstream(kScratch / "sheet.csv", std::ios::trunc) << kSheet;
  }
};

}  // namespace

TEST_F(MpiPredict, TwoRanksWriteTheOneRanksCsvAndAKilledStudyResumes) {
  // One rank on the suite's cache (its bed, made there if no test has yet): the reference CSV.
  const fs::path one_cache = kSuiteCache;
  const auto one = run_process(DRAFTLAB_EXE, predict_args(one_cache, kScratch / "one.csv"));
  ASSERT_EQ(one.exit_status, 0) << one.err;
  const std::string reference = slurp_file((kScratch / "one.csv").string());

  // Two ranks on a cache with only the bed; one rank is killed once the first result is stored.
  const fs::path cache = kScratch / "cache_two";
  copy_bed(one_cache, cache);
  ASSERT_EQ(results_in(cache), 0);
  fs::remove(kScratch / "two.csv");
  {
    Child run(DRAFTLAB_MPIEXEC, mpirun(2, predict_args(cache, kScratch / "two.csv")));
    const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(10);
    while (results_in(cache) == 0 && run.running() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(run.running()) << run.err();
    const auto ranks = ranks_of(run.pid());
    ASSERT_EQ(ranks.size(), 2u) << "mpirun's ranks";
    ::kill(ranks.back(), SIGKILL);
    EXPECT_NE(run.wait(std::chrono::minutes(2)), 0) << "mpirun ends the study when a rank dies";
  }
  EXPECT_FALSE(fs::exists(kScratch / "two.csv"));
  const int stored = results_in(cache);
  ASSERT_GE(stored, 1);
  ASSERT_LT(stored, 2) << "the kill came after the study's end";

  // The rerun simulates only what was not stored, and writes the one rank's bytes.
  const auto rerun = run_process(DRAFTLAB_MPIEXEC, mpirun(2, predict_args(cache, kScratch / "two.csv")));
  ASSERT_EQ(rerun.exit_status, 0) << rerun.err;
  EXPECT_EQ(slurp_file((kScratch / "two.csv").string()), reference);
  std::ostringstream summary;
  summary << "2 treatments (1 bed each) on 2 ranks: " << 2 - stored << " simulated, " << stored << " cached";
  EXPECT_NE(rerun.err.find(summary.str()), std::string::npos) << rerun.err;
  EXPECT_NE(rerun.err.find("[dem] rank 1 ("), std::string::npos) << rerun.err;  // each rank's account
  EXPECT_EQ(results_in(cache), 2);
}

// calibrate repose --grid: the ranks share the grid's runs through --cache; the grid CSV and the
// calibration file are the one rank's, byte for byte. Two cohesionless sets (their heaps collapse
// at once: seconds each at `check`).
TEST_F(MpiPredict, CalibrateGridOnTwoRanksWritesTheOneRanksFiles) {
  const auto grid = kScratch / "grid.csv";
  std::ofstream(grid, std::ios::trunc) << "sim_no,surface_energy_J_m2,restitution,static_friction,rolling_friction,"
                                          "angle_of_repose_deg\n1,0,0.1,0.4,0.06,20\n2,0,0.2,0.4,0.06,21\n";
  const auto args = [&](const std::string& tag, bool cache) {
    std::vector<std::string> a = {"calibrate", "repose", "--fidelity", kFidelity, "--target", "34", "--grid",
                                  "--appendix-c", grid.string(), "--grid-out", (kScratch / ("grid_" + tag + ".csv")).string(),
                                  "--out", (kScratch / ("cal_" + tag + ".txt")).string(), "--threads", "1"};
    if (cache) a.insert(a.end(), {"--cache", (kScratch / ("grid_cache_" + tag)).string()});
    return a;
  };
  fs::remove_all(kScratch / "grid_cache_two");
  const auto one = run_process(DRAFTLAB_EXE, args("one", false));
  ASSERT_EQ(one.exit_status, 0) << one.err;
  const auto two = run_process(DRAFTLAB_MPIEXEC, mpirun(2, args("two", true)));
  ASSERT_EQ(two.exit_status, 0) << two.err;
  EXPECT_EQ(slurp_file((kScratch / "grid_two.csv").string()), slurp_file((kScratch / "grid_one.csv").string()));
  EXPECT_EQ(slurp_file((kScratch / "cal_two.txt").string()), slurp_file((kScratch / "cal_one.txt").string()));
  EXPECT_NE(two.err.find("[repose] rank 1 ("), std::string::npos) << two.err;
  // Without --cache the ranks could not share: refused before any run (exit 2, the option named).
  const auto refused = run_process(DRAFTLAB_MPIEXEC, mpirun(2, args("none", false)));
  EXPECT_NE(refused.exit_status, 0);
  EXPECT_NE(refused.err.find("--cache"), std::string::npos) << refused.err;
}

// calibrate soil: the ranks share the screen's runs (independent parameter sets) through
// --cache; rank 0's search then reads them back, and the calibration file is the one rank's,
// byte for byte. The cheapest lab: a bulk density target on the small lab at `check`, a screen
// of two (about 10 s a run on this machine).
TEST_F(MpiPredict, CalibrateSoilScreenOnTwoRanksWritesTheOneRanksFile) {
  const auto targets = kScratch / "soil_targets.csv";
  std::ofstream(targets, std::ios::trunc) << "target,value,uncertainty,source\nbulk_density_kg_per_m3,1300,30,test\n";
  const auto args = [&](const std::string& tag, bool cache) {
    std::vector<std::string> a = {"calibrate", "soil", "--targets", targets.string(), "--fidelity", kFidelity,
                                  "--lab-size", "small", "--particle-density", "2200", "--screen", "2",
                                  "--max-runs", "2", "--out", (kScratch / ("soil_" + tag + ".txt")).string(),
                                  "--threads", "1"};
    if (cache) a.insert(a.end(), {"--cache", (kScratch / ("soil_cache_" + tag)).string()});
    return a;
  };
  fs::remove_all(kScratch / "soil_cache_two");
  const auto one = run_process(DRAFTLAB_EXE, args("one", false));
  ASSERT_EQ(one.exit_status, 0) << one.err;
  const auto two = run_process(DRAFTLAB_MPIEXEC, mpirun(2, args("two", true)));
  ASSERT_EQ(two.exit_status, 0) << two.err;
  EXPECT_EQ(slurp_file((kScratch / "soil_two.txt").string()), slurp_file((kScratch / "soil_one.txt").string()));
  EXPECT_NE(two.err.find("[soil] rank 1 ("), std::string::npos) << two.err;
  EXPECT_NE(two.err.find("[soil] rank 0 ("), std::string::npos) << two.err;
  // Without --cache the ranks could not share: refused before any run (exit 2, the option named).
  const auto refused = run_process(DRAFTLAB_MPIEXEC, mpirun(2, args("none", false)));
  EXPECT_NE(refused.exit_status, 0);
  EXPECT_NE(refused.err.find("--cache"), std::string::npos) << refused.err;
}

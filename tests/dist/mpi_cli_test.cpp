// `mpirun -np 2 draftlab predict --model dem` end to end on a small study at the `check` preset
// (one small bed, the suite's): the two ranks' CSV is byte for byte the one rank's, and a
// study whose rank is killed mid-treatment is completed by a rerun that simulates only what the
// killed run had not stored. The calibrations' shared runs likewise (repose --grid, soil's
// screen) and soiltest's (the stresses of shear and triaxial, the heaps of repose). Built only
// with -DDRAFTLAB_MPI=ON.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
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

// A treatment that does not steady (rank 1's first job, 6 km/h, under an allowance of 0.05:
// measured drifts at `check`, rake 45: 3 km/h 20 cm 1.5 %, 15 cm 3.4 %, rake 75 15 cm 4.2 %,
// 6 km/h 10 cm -15 %, 2026-12-25): rank 1 caches it as not ready and goes on with its next job,
// so each rank simulates two, and the CSV (the not-ready row included) is the one rank's.
TEST_F(MpiPredict, ARankWhoseTreatmentIsNotSteadyGoesOnAndTheCsvIsTheOneRanks) {
  std::ofstream(kScratch / "unsteady.csv", std::ios::trunc)
      << "block,speed_kph,rake_deg,depth_cm\n1,3,45,20\n1,6,45,10\n1,3,45,15\n1,3,75,15\n";
  const auto args = [&](const fs::path& cache, const std::string& out) {
    return std::vector<std::string>{"predict", "--model", "dem", "--fidelity", kFidelity, "--steady-drift", "0.05",
                                    "--treatments", (kScratch / "unsteady.csv").string(), "--cache", cache.string(),
                                    "--out", (kScratch / out).string(), "--threads", "1"};
  };
  const auto one = run_process(DRAFTLAB_EXE, args(kSuiteCache, "unsteady_one.csv"));
  ASSERT_EQ(one.exit_status, 1) << one.err;
  const fs::path cache = kScratch / "cache_unsteady";
  copy_bed(kSuiteCache, cache);
  const auto two = run_process(DRAFTLAB_MPIEXEC, mpirun(2, args(cache, "unsteady_two.csv")));
  EXPECT_EQ(two.exit_status, 1) << two.err;
  EXPECT_EQ(slurp_file((kScratch / "unsteady_two.csv").string()), slurp_file((kScratch / "unsteady_one.csv").string()));
  for (const char* rank : {"[dem] rank 0 (", "[dem] rank 1 ("}) {
    const auto at = two.err.find(rank);
    ASSERT_NE(at, std::string::npos) << two.err;
    EXPECT_NE(two.err.substr(at, two.err.find('\n', at) - at).find("): 2 simulated"), std::string::npos) << two.err;
  }
  EXPECT_NE(two.err.find("1 treatment not ready"), std::string::npos) << two.err;
}

namespace {

// A calibration whose independent runs the ranks share through --cache: one rank without a
// cache, then two ranks with a fresh one; every file files(TAG) names is the one rank's, byte
// for byte, and each rank reported on `what`. Two ranks without --cache are refused before any
// run (exit 2, the option named). args(TAG) names the run's output files by TAG.
using ArgsOf = std::function<std::vector<std::string>(const std::string& tag)>;
using FilesOf = std::function<std::vector<fs::path>(const std::string& tag)>;
void expect_two_ranks_write_the_one_ranks_files(const std::string& what, const ArgsOf& args, const FilesOf& files) {
  const fs::path cache = kScratch / (what + "_cache_two");
  fs::remove_all(cache);
  const auto one = run_process(DRAFTLAB_EXE, args("one"));
  ASSERT_EQ(one.exit_status, 0) << one.err;
  auto shared = args("two");
  shared.insert(shared.end(), {"--cache", cache.string()});
  const auto two = run_process(DRAFTLAB_MPIEXEC, mpirun(2, shared));
  ASSERT_EQ(two.exit_status, 0) << two.err;
  const auto ones = files("one"), twos = files("two");
  for (std::size_t k = 0; k < ones.size(); ++k)
    EXPECT_EQ(slurp_file(twos[k].string()), slurp_file(ones[k].string())) << twos[k];
  for (const char* rank : {"0", "1"})
    EXPECT_NE(two.err.find("[" + what + "] rank " + rank + " ("), std::string::npos) << two.err;
  const auto refused = run_process(DRAFTLAB_MPIEXEC, mpirun(2, args("none")));
  EXPECT_NE(refused.exit_status, 0);
  EXPECT_NE(refused.err.find("--cache"), std::string::npos) << refused.err;
}

}  // namespace

// calibrate repose --grid: the ranks share the grid's runs; the grid CSV and the calibration
// file are the one rank's. Two cohesionless sets (their heaps collapse at once: seconds each at
// `check`).
TEST_F(MpiPredict, CalibrateGridOnTwoRanksWritesTheOneRanksFiles) {
  const auto grid = kScratch / "grid.csv";
  std::ofstream(grid, std::ios::trunc) << "sim_no,surface_energy_J_m2,restitution,static_friction,rolling_friction,"
                                          "angle_of_repose_deg\n1,0,0.1,0.4,0.06,20\n2,0,0.2,0.4,0.06,21\n";
  const auto files = [](const std::string& tag) -> std::vector<fs::path> {
    return {kScratch / ("grid_" + tag + ".csv"), kScratch / ("cal_" + tag + ".txt")};
  };
  expect_two_ranks_write_the_one_ranks_files("repose", [&](const std::string& tag) -> std::vector<std::string> {
    return {"calibrate", "repose", "--fidelity", kFidelity, "--target", "34", "--grid", "--appendix-c", grid.string(),
            "--grid-out", files(tag)[0].string(), "--out", files(tag)[1].string(), "--threads", "1"};
  }, files);
}

// calibrate soil: the ranks share the screen's runs (independent parameter sets); rank 0's
// search then reads them back, and the calibration file is the one rank's. The cheapest lab: a
// bulk density target on the small lab at `check`, a screen of two (about 10 s a run on this
// machine).
TEST_F(MpiPredict, CalibrateSoilScreenOnTwoRanksWritesTheOneRanksFile) {
  const auto targets = kScratch / "soil_targets.csv";
  std::ofstream(targets, std::ios::trunc) << "target,value,uncertainty,source\nbulk_density_kg_per_m3,1300,30,test\n";
  const auto files = [](const std::string& tag) -> std::vector<fs::path> { return {kScratch / ("soil_" + tag + ".txt")}; };
  expect_two_ranks_write_the_one_ranks_files("soil", [&](const std::string& tag) -> std::vector<std::string> {
    return {"calibrate", "soil", "--targets", targets.string(), "--fidelity", kFidelity, "--lab-size", "small",
            "--particle-density", "2200", "--screen", "2", "--max-runs", "2", "--out", files(tag)[0].string(),
            "--threads", "1"};
  }, files);
}

namespace {

// soiltest's JSON less its cost figures, cpu_s and wall_s (this run's, rank 0's process: they
// differ between any two runs); every other line is the test's own.
std::string figures_of(const fs::path& json) {
  std::istringstream in(slurp_file(json.string()));
  std::string out, line;
  while (std::getline(in, line))
    if (line.find("\"cpu_s\":") == std::string::npos && line.find("\"wall_s\":") == std::string::npos)
      out += line + "\n";
  return out;
}

// The cache's entries of one kind (a stress's figures: lab-stress/1; a repose heap's: repose-heap/1).
int entries_of(const fs::path& cache, const std::string& kind) {
  int n = 0;
  if (fs::exists(cache))
    for (const auto& e : fs::directory_iterator(cache))
      n += e.path().extension() == ".txt" && slurp_file(e.path().string()).find("kind=" + kind + "\n") !=
                                                 std::string::npos;
  return n;
}

// The small lab at `check` with one thread: whole tests in seconds of CPU on this machine
// (triaxial 8 s, shear 14 s and 8.7 s with the ring at 0.2 m/s, a repose heap 2.5 s).
std::vector<std::string> soiltest_args(const std::string& test, const fs::path& json,
                                       const std::vector<std::string>& more = {}) {
  std::vector<std::string> a = {"soiltest", test, "--fidelity", kFidelity, "--lab-size", "small",
                                "--threads", "1", "--json", json.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

}  // namespace

// soiltest triaxial: the ranks share the three confining pressures (each cell a copy of the one
// sample, made by one rank in the cache, the other waiting for it), and rank 0's JSON is the one
// rank's. A run whose rank is killed once the first pressure is stored is completed by a rerun
// that simulates only the pressures not stored.
TEST_F(MpiPredict, SoiltestTriaxialOnTwoRanksWritesTheOneRanksJsonAndAKilledRunResumes) {
  const auto one = run_process(DRAFTLAB_EXE, soiltest_args("triaxial", kScratch / "triaxial_one.json"));
  ASSERT_EQ(one.exit_status, 0) << one.err;
  const std::string reference = figures_of(kScratch / "triaxial_one.json");

  const fs::path cache = kScratch / "triaxial_cache";
  fs::remove_all(cache);
  const auto json = kScratch / "triaxial_two.json";
  fs::remove(json);
  const auto args = soiltest_args("triaxial", json, {"--cache", cache.string()});
  {
    Child run(DRAFTLAB_MPIEXEC, mpirun(2, args));
    const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    while (entries_of(cache, "lab-stress/1") == 0 && run.running() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(run.running()) << run.err();
    const auto ranks = ranks_of(run.pid());
    ASSERT_EQ(ranks.size(), 2u) << "mpirun's ranks";
    ::kill(ranks.back(), SIGKILL);
    EXPECT_NE(run.wait(std::chrono::minutes(2)), 0) << "mpirun ends the run when a rank dies";
  }
  EXPECT_FALSE(fs::exists(json));
  const int stored = entries_of(cache, "lab-stress/1");
  ASSERT_GE(stored, 1);
  ASSERT_LT(stored, 3) << "the kill came after the test's end";

  const auto rerun = run_process(DRAFTLAB_MPIEXEC, mpirun(2, args));
  ASSERT_EQ(rerun.exit_status, 0) << rerun.err;
  EXPECT_EQ(figures_of(json), reference);
  std::ostringstream summary;
  summary << "3 confining pressures on 2 ranks: " << 3 - stored << " simulated, " << stored << " cached";
  EXPECT_NE(rerun.err.find(summary.str()), std::string::npos) << rerun.err;
  EXPECT_NE(rerun.err.find("[soiltest] rank 1 ("), std::string::npos) << rerun.err;
  EXPECT_EQ(entries_of(cache, "lab-stress/1"), 3);
}

// soiltest shear (each normal stress's whole curve travels through the cache; the ring at 0.2
// m/s, four times the default, to keep the suite short) and repose (two heaps, one a rank): two
// ranks write the one rank's JSON; without --cache they are refused before any run (exit 2,
// the option named).
TEST_F(MpiPredict, SoiltestShearAndReposeOnTwoRanksWriteTheOneRanksJson) {
  for (const auto& [test, more] : {std::pair<std::string, std::vector<std::string>>{"shear", {"--shear-speed", "0.2"}},
                                   std::pair<std::string, std::vector<std::string>>{"repose", {"--repeats", "2"}}}) {
    const auto one = run_process(DRAFTLAB_EXE, soiltest_args(test, kScratch / (test + "_one.json"), more));
    ASSERT_EQ(one.exit_status, 0) << one.err;
    const fs::path cache = kScratch / (test + "_cache");
    fs::remove_all(cache);
    auto shared = more;
    shared.insert(shared.end(), {"--cache", cache.string()});
    const auto two = run_process(DRAFTLAB_MPIEXEC, mpirun(2, soiltest_args(test, kScratch / (test + "_two.json"), shared)));
    ASSERT_EQ(two.exit_status, 0) << two.err;
    EXPECT_EQ(figures_of(kScratch / (test + "_two.json")), figures_of(kScratch / (test + "_one.json"))) << test;
    for (const char* rank : {"0", "1"})
      EXPECT_NE(two.err.find(std::string("[soiltest] rank ") + rank + " ("), std::string::npos) << two.err;
    EXPECT_EQ(entries_of(cache, test == "shear" ? "lab-stress/1" : "repose-heap/1"), test == "shear" ? 3 : 2);
  }
  const auto refused =
      run_process(DRAFTLAB_MPIEXEC, mpirun(2, soiltest_args("repose", kScratch / "repose_none.json", {"--repeats", "2"})));
  EXPECT_EQ(refused.exit_status, 2) << refused.err;
  EXPECT_NE(refused.err.find("--cache"), std::string::npos) << refused.err;
}

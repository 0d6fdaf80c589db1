// `calibrate soil` end to end on a tiny budget: the table it prints is what `soiltest` gives for
// the calibration file it writes; soiltest with --cache gives the plain run's figures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "child.hpp"
#include "run_process.hpp"
#include "scratch.hpp"

using draftlab::testing::run_process;
using draftlab::testing::slurp_file;

namespace {

std::filesystem::path scratch_dir() { return draftlab::testing::scratch_dir("cli_soil_lab_sim"); }

// The number after "KEY": in a JSON text (the first one).
double json_number(const std::string& text, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)")))
    throw std::runtime_error("no " + key + " in\n" + text);
  return std::stod(m[1]);
}

}  // namespace

TEST(CliSoilLabSim, CalibrationTableIsWhatSoiltestGivesForItsFile) {
  const auto d = scratch_dir();
  {
    std::ofstream t(d / "targets.csv", std::ios::trunc);
    t << "target,value,uncertainty,source\nbulk_density_kg_per_m3,1300,30,test\n";
  }
  const auto cal = (d / "soil_cal.txt").string(), table = (d / "table.json").string(),
             density = (d / "density.json").string();
  std::filesystem::remove(cal);
  const auto r = run_process(DRAFTLAB_EXE, {"calibrate", "soil", "--targets", (d / "targets.csv").string(), "--out",
                                            cal, "--json", table, "--lab-size", "small", "--particle-density", "2200",
                                            "--screen", "2", "--max-runs", "2"});
  ASSERT_EQ(r.exit_status, 0) << r.err << r.out;
  std::printf("%s", r.out.c_str());
  const std::string t = slurp_file(table);
  const double achieved = json_number(t, "achieved");
  const auto s = run_process(DRAFTLAB_EXE, {"soiltest", "density", "--calibration", cal, "--json", density});
  ASSERT_EQ(s.exit_status, 0) << s.err << s.out;
  std::printf("%s", s.out.c_str());
  const double measured = json_number(slurp_file(density), "bulk_density_kg_per_m3");
  EXPECT_NEAR(measured, achieved, 1e-9 * achieved);  // the same sample, made again from the file
  EXPECT_NEAR(achieved, 1300, 0.02 * 1300);           // the platen bed made to the target (2 %)
  EXPECT_NE(slurp_file(cal).find("format = draftlab-dem-calibration/2"), std::string::npos);
}

namespace {

// soiltest's JSON less this run's cost (cpu_s, wall_s), which differs between any two runs.
std::string figures_of(const std::filesystem::path& json) {
  std::istringstream in(slurp_file(json.string()));
  std::string out, line;
  while (std::getline(in, line))
    if (line.find("\"cpu_s\":") == std::string::npos && line.find("\"wall_s\":") == std::string::npos)
      out += line + "\n";
  return out;
}

}  // namespace

// soiltest triaxial with --cache (the pieces a rank would run: the sample read back from its
// checkpoint, each pressure's figures from its entry) gives the plain run's JSON, and a rerun
// reads every pressure back (no entry is written again). The small lab at `check`, the platen at
// 0.2 m/s: about 5 s of CPU a run on this machine.
TEST(CliSoilLabSim, TriaxialWithACacheIsThePlainRunAndARerunSimulatesNothing) {
  const auto d = scratch_dir();
  const auto cache = d / "triaxial_cache";
  std::filesystem::remove_all(cache);
  const auto args = [&](const std::string& json) -> std::vector<std::string> {
    return {"soiltest", "triaxial", "--fidelity", "check", "--lab-size", "small", "--triaxial-speed", "0.2",
            "--threads", "1", "--json", (d / json).string()};
  };
  const auto plain = run_process(DRAFTLAB_EXE, args("triaxial_plain.json"));
  ASSERT_EQ(plain.exit_status, 0) << plain.err;
  auto cached_args = args("triaxial_cached.json");
  cached_args.insert(cached_args.end(), {"--cache", cache.string()});
  const auto cached = run_process(DRAFTLAB_EXE, cached_args);
  ASSERT_EQ(cached.exit_status, 0) << cached.err;
  EXPECT_EQ(figures_of(d / "triaxial_cached.json"), figures_of(d / "triaxial_plain.json"));

  std::map<std::filesystem::path, std::filesystem::file_time_type> stresses;
  for (const auto& e : std::filesystem::directory_iterator(cache))
    if (e.path().extension() == ".txt" && slurp_file(e.path().string()).find("kind=lab-stress/1\n") != std::string::npos)
      stresses[e.path()] = e.last_write_time();
  ASSERT_EQ(stresses.size(), 3u) << "one entry per confining pressure";
  const auto rerun = run_process(DRAFTLAB_EXE, cached_args);
  ASSERT_EQ(rerun.exit_status, 0) << rerun.err;
  EXPECT_EQ(figures_of(d / "triaxial_cached.json"), figures_of(d / "triaxial_plain.json"));
  for (const auto& [path, written] : stresses) EXPECT_EQ(std::filesystem::last_write_time(path), written) << path;
}

// Cone index rises with compaction: the same elasto-plastic (EEPA) soil pressed to 10 and to 100 kPa
// before the cone goes in. A denser soil resists the cone more at every moisture (Ayers and
// Perumpral 1982, "Moisture and density effect on cone index", Trans. ASAE 25(5) 1169-1172). Elastic Hertz spheres spring back from the platen (1326-1345 kg/m3 at any stress
// here), so the plastic law is what makes a compaction a cone can feel. Measured: 1445 and 1491
// kg/m3, 401 +- 74 and 777 +- 94 kPa (small lab, fast particles, about 25 s of CPU).
TEST(CliSoilLabSim, ConeIndexRisesWithCompaction) {
  const auto d = scratch_dir();
  {
    std::ofstream c(d / "eepa_soil.txt", std::ios::trunc);
    c << "format = draftlab-dem-calibration/2\nsurface_energy_J_per_m2 = 0\nrestitution = 0.2\nstatic_friction = 0.5\n"
         "rolling_friction = 0.05\ntarget_angle_deg = 0\nmeasured_angle_deg = 0\nfidelity = fast\nmethod = manual\n"
         "simulations = 0\nengine_version = test\nparticle_density_kg_per_m3 = 2204\nbed_preparation = none\n"
         "lab_size = small\nstrength_test = triaxial\nnormal_stresses_kPa = 10,20,40\nconfining_kPa = 10,20,40\n"
         "lab_seed = 1\nnormal_law = eepa\neepa_plasticity_ratio = 0.8\neepa_adhesive_stiffness = 20000\n"
         "eepa_constant_pull_off_N = 0.01\n";
  }
  auto cone = [&](const std::string& preparation) {
    const auto json = (d / ("cone_" + preparation.substr(7) + ".json")).string();
    const auto r = run_process(DRAFTLAB_EXE, {"soiltest", "cone", "--calibration", (d / "eepa_soil.txt").string(),
                                              "--preparation", preparation, "--threads", "1", "--json", json});
    EXPECT_EQ(r.exit_status, 0) << r.err;
    const std::string text = slurp_file(json);
    return std::tuple{json_number(text, "bulk_density_kg_per_m3"), json_number(text, "cone_index_kPa"),
                      json_number(text, "cone_index_se_kPa")};
  };
  const auto [loose_density, loose_kPa, loose_se] = cone("stress:10");
  const auto [dense_density, dense_kPa, dense_se] = cone("stress:100");
  EXPECT_GT(dense_density, loose_density);
  EXPECT_GT(dense_kPa - loose_kPa, 2 * std::hypot(loose_se, dense_se))
      << loose_kPa << " +- " << loose_se << " at " << loose_density << " kg/m3, " << dense_kPa << " +- " << dense_se
      << " at " << dense_density;
}

// --samples 2: each set's figures are the mean of two lab samples (seeds 1 and 2), with the two
// samples' scatter as their standard error; each sample is what soiltest gives with its seed.
TEST(CliSoilLabSim, SamplesAreAveragedOverSeeds) {
  const auto d = scratch_dir();
  {
    std::ofstream t(d / "targets2.csv", std::ios::trunc);
    t << "target,value,uncertainty,source\nbulk_density_kg_per_m3,1300,30,test\n";
  }
  const auto cal = (d / "soil_cal2.txt").string(), table = (d / "table2.json").string();
  const auto r = run_process(DRAFTLAB_EXE, {"calibrate", "soil", "--targets", (d / "targets2.csv").string(), "--out", cal,
                                            "--json", table, "--lab-size", "small", "--particle-density", "2200",
                                            "--screen", "1", "--max-runs", "1", "--samples", "2"});
  ASSERT_EQ(r.exit_status, 0) << r.err << r.out;
  const std::string t = slurp_file(table);
  double each[2];
  for (int seed : {1, 2}) {
    const auto json = (d / ("density_seed" + std::to_string(seed) + ".json")).string();
    const auto s = run_process(DRAFTLAB_EXE, {"soiltest", "density", "--calibration", cal, "--seed", std::to_string(seed),
                                              "--json", json});
    ASSERT_EQ(s.exit_status, 0) << s.err;
    each[seed - 1] = json_number(slurp_file(json), "bulk_density_kg_per_m3");
  }
  const double mean = (each[0] + each[1]) / 2, se = std::abs(each[0] - each[1]) / 2;  // sd / sqrt(2), n = 2
  EXPECT_NEAR(json_number(t, "achieved"), mean, 1e-9 * mean) << t;
  EXPECT_NEAR(json_number(t, "achieved_se"), se, 1e-9 * mean + 1e-12) << t;
  EXPECT_NE(slurp_file(cal).find("the mean of 2 lab samples (seeds 1 to 2)"), std::string::npos);
}

// The DEM through the command line: bad input is refused with exit status 2 before any
// simulation starts, and the output file is left as it was.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "child.hpp"
#include "run_process.hpp"
#include "scratch.hpp"

using draftlab::testing::run_process;
using draftlab::testing::slurp_file;

namespace {

std::string scratch(const std::string& name, const std::string& content) {
  return draftlab::testing::scratch_file("cli_dem", name, content);
}

}  // namespace

TEST(CliDem, UnknownRakeIsBadInputAndLeavesTheOutput) {
  const auto t = scratch("rake50.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,50,15\n");
  const auto out = scratch("out_rake.csv", "keep me\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out", out, "--cache",
                                            std::string(DRAFTLAB_BINARY_DIR) + "/test_scratch/cli_dem/cache"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("rake_deg"), std::string::npos) << r.err;
  EXPECT_EQ(slurp_file(out), "keep me\n");
}

TEST(CliDem, DepthBeyondTheBinIsBadInput) {
  // The second row is too deep: refused before the first row's bed is made, file and line named.
  const auto t = scratch("deep.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,15\n1,3,45,60\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out",
                                            scratch("out_deep.csv", ""), "--cache",
                                            std::string(DRAFTLAB_BINARY_DIR) + "/test_scratch/cli_dem/cache"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("deep.csv:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("depth_cm"), std::string::npos) << r.err;
}

TEST(CliDem, MissingCalibrationFileIsBadInput) {
  const auto t = scratch("ok.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,15\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out",
                                            scratch("out_cal.csv", ""), "--calibration", "/nonexistent/cal.txt"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/cal.txt"), std::string::npos) << r.err;
}

TEST(CliDem, UnknownFidelityIsBadInput) {
  const auto t = scratch("ok2.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,15\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out",
                                            scratch("out_fid.csv", ""), "--fidelity", "ultra"});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--fidelity"), std::string::npos) << r.err;
}

TEST(CliDem, CalibrateRefusesAnImpossibleTargetAndAMissingTest) {
  // Each refused naming the field, before any simulation.
  auto refused_naming = [](const std::vector<std::string>& args, const std::string& field) {
    const auto r = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find(field), std::string::npos) << r.err;
  };
  refused_naming({"calibrate", "repose", "--target", "95"}, "--target");
  refused_naming({"calibrate", "repose"}, "--target");  // no target
  refused_naming({"calibrate", "slump", "--target", "34"}, "slump");
  refused_naming({"calibrate", "repose", "--target", "34", "--fidelity", "x"}, "--fidelity");
  refused_naming({"calibrate", "repose", "--target", "34", "--start", "5,0.2"}, "--start");
  refused_naming({"calibrate", "repose", "--target", "34", "--repeats", "0"}, "--repeats");
}

TEST(CliDem, CalibrateGridRefusesAMalformedAppendixC) {
  // A bad number in the grid: file, line and column named, exit 2, no calibration file written.
  const auto grid = scratch("bad_c.csv",
                            "sim_no,surface_energy_J_m2,restitution,static_friction,rolling_friction,"
                            "angle_of_repose_deg\n1,5,0.1,0.2,0.06,26.75\n2,5,zero,0.2,0.12,22.92\n");
  const auto cal = scratch("never_written.txt", "");
  std::filesystem::remove(cal);
  const auto r = run_process(DRAFTLAB_EXE, {"calibrate", "repose", "--target", "34", "--grid", "--appendix-c", grid,
                                            "--out", cal});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("bad_c.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3"), std::string::npos) << r.err;  // line 3
  EXPECT_NE(r.err.find("restitution"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(cal));
}

TEST(CliDem, MalformedCalibrationFileNamesLineAndField) {
  const auto cal = scratch("bad_cal.txt",
                           "format = draftlab-dem-calibration/1\nsurface_energy_J_per_m2 = 5\nrestitution = 0.2\n"
                           "static_friction = lots\nrolling_friction = 0.06\ntarget_angle_deg = 34\n"
                           "measured_angle_deg = 34\nfidelity = fast\nmethod = grid\nsimulations = 1\n"
                           "engine_version = 0.1.0\n");
  const auto t = scratch("ok3.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,15\n");
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out",
                                            scratch("out_badcal.csv", ""), "--calibration", cal});
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("bad_cal.txt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4"), std::string::npos) << r.err;  // line 4
  EXPECT_NE(r.err.find("static_friction"), std::string::npos) << r.err;
}

TEST(CliDem, ListModelsShowsTheDemAvailable) {
  const auto r = run_process(DRAFTLAB_EXE, {"predict", "--list-models"});
  EXPECT_EQ(r.exit_status, 0);
  const auto at = r.out.find("dem ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("not available", at), std::string::npos) << r.out;
}

namespace {

// An axis-aligned box as ASCII STL, outward counter-clockwise facets; `drop` facets left out at the
// end (an open surface); every coordinate times `scale`.
std::string box_stl(double scale, int drop) {
  const double lo[3] = {-0.012, -0.025, 0}, hi[3] = {0, 0.025, 0.5};
  auto corner = [&](int k) {
    std::ostringstream v;
    v << (k & 1 ? hi[0] : lo[0]) * scale << ' ' << (k & 2 ? hi[1] : lo[1]) * scale << ' '
      << (k & 4 ? hi[2] : lo[2]) * scale;
    return v.str();
  };
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::ostringstream s;
  s << "solid box\n";
  int written = 0;
  for (const auto& f : faces)
    for (const auto& tri : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      if (written++ >= 12 - drop) continue;
      s << " facet normal 0 0 0\n  outer loop\n";
      for (int k : tri) s << "   vertex " << corner(k) << "\n";
      s << "  endloop\n endfacet\n";
    }
  s << "endsolid box\n";
  return s.str();
}

}  // namespace

TEST(CliDem, TineStlNotClosedOrNotInMetresIsBadInput) {
  // Refused when the model is made, before any bed: file and --tine-stl named, and what is wrong.
  const auto t = scratch("stl_ok.csv", "block,speed_kph,rake_deg,depth_cm\n1,3,45,15\n");
  auto refused = [&](const std::string& name, const std::string& stl, const std::string& what) {
    const auto file = scratch(name, stl);
    const auto out = scratch("out_" + name + ".csv", "keep me\n");
    const auto r = run_process(DRAFTLAB_EXE, {"predict", "--model", "dem", "--treatments", t, "--out", out,
                                              "--tine-stl", file, "--cache",
                                              std::string(DRAFTLAB_BINARY_DIR) + "/test_scratch/cli_dem/cache"});
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--tine-stl"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(slurp_file(out), "keep me\n");
  };
  refused("open.stl", box_stl(1, 1), "3 open edges");  // a facet missing: a hole of three edges
  refused("millimetres.stl", box_stl(1000, 0), "millimetres");
}

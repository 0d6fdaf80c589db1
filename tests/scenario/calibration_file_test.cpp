#include <gtest/gtest.h>

#include <fstream>

#include "draftlab/core/error.hpp"
#include "draftlab/scenario/calibration.hpp"

using namespace draftlab::scenario;

namespace {
std::filesystem::path scratch(const std::string& name) {
  auto d = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "test_scratch";
  std::filesystem::create_directories(d);
  return d / name;
}
}  // namespace

TEST(CalibrationFile, RoundTrips) {
  Calibration c;
  c.contact = {7.5, 0.25, 0.45, 0.07};
  c.target_angle_deg = 34;
  c.measured_angle_deg = 33.8;
  c.fidelity = "fast";
  c.method = "nelder-mead";
  c.simulations = 12;
  c.engine_version = "0.1.0";
  write_calibration(scratch("cal.txt"), c);
  const Calibration r = read_calibration(scratch("cal.txt"));
  EXPECT_EQ(r.contact.surface_energy_J_per_m2, 7.5);
  EXPECT_EQ(r.contact.rolling_friction, 0.07);
  EXPECT_EQ(r.measured_angle_deg, 33.8);
  EXPECT_EQ(r.fidelity, "fast");
  EXPECT_EQ(r.simulations, 12);
}

TEST(CalibrationFile, MissingFileIsBadInput) {
  EXPECT_THROW(read_calibration(scratch("does_not_exist.txt")), draftlab::InputError);
}

TEST(CalibrationFile, ErrorsNameLineAndField) {
  std::ofstream(scratch("bad.txt")) << "format = draftlab-dem-calibration/1\n# c\nrestitution = high\n";
  try {
    read_calibration(scratch("bad.txt"));
    FAIL();
  } catch (const draftlab::InputError& e) {
    // surface_energy is missing, but restitution is read after it: whichever comes first is named
    EXPECT_FALSE(e.where().field.empty());
  }
  std::ofstream(scratch("typo.txt")) << "format = draftlab-dem-calibration/1\nstatic_frcition = 0.4\n";
  try {
    read_calibration(scratch("typo.txt"));
    FAIL();
  } catch (const draftlab::InputError& e) {
    EXPECT_EQ(e.where().field, "static_frcition");
    EXPECT_EQ(e.where().line, 2);
  }
}

TEST(AppendixC, GridHas94RunsWithTheChosenSet) {
  const auto rows = read_appendix_c(std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_c_calibration.csv");
  EXPECT_EQ(rows.size(), 94u);  // thesis 5.4.4: 94 batch simulations
  // Table 5.10: simulation 9, 5 J/m2, e 0.2, mu_s 0.4, mu_r 0.06 -> 33.6 deg.
  EXPECT_EQ(rows[8].sim_no, 9);
  EXPECT_DOUBLE_EQ(*rows[8].thesis_angle_deg, 33.6);
  EXPECT_FALSE(rows[12].thesis_angle_deg);  // "sticky"
}

#include <gtest/gtest.h>

#include "draftlab/core/units.hpp"

using namespace draftlab::units;

// 1 km/h = 1000 m / 3600 s by definition of the units.
TEST(Units, KilometresPerHourToMetresPerSecond) {
  EXPECT_DOUBLE_EQ(kph_to_m_per_s(3.6), 1.0);
  EXPECT_DOUBLE_EQ(kph_to_m_per_s(5.0), 5.0 / 3.6);
  EXPECT_DOUBLE_EQ(m_per_s_to_kph(kph_to_m_per_s(3.0)), 3.0);
}

TEST(Units, KilonewtonsAndNewtons) {
  EXPECT_DOUBLE_EQ(kN_to_N(1.07), 1070.0);
  EXPECT_DOUBLE_EQ(N_to_kN(1070.0), 1.07);
}

// Thesis 4.2.1: draft divided by the 5 cm tine width gives kN/cm.
TEST(Units, SpecificDraftIsDraftPerCentimetreOfWidth) {
  EXPECT_DOUBLE_EQ(specific_draft_kN_per_cm(2.0, 5.0), 0.4);
  EXPECT_DOUBLE_EQ(draft_kN_from_specific(0.4, 5.0), 2.0);
}

// P = F v: 1 kN at 3.6 km/h (1 m/s) is 1 kW.
TEST(Units, DrawbarPowerIsForceTimesSpeed) { EXPECT_DOUBLE_EQ(drawbar_power_kW(1.0, 3.6), 1.0); }

// The pound-force is 0.45359237 kg times standard gravity 9.80665 m/s^2 (both exact by definition).
TEST(Units, PoundForceIsDefinedFromThePoundAndStandardGravity) {
  EXPECT_NEAR(kNewtonsPerPoundForce, 0.45359237 * 9.80665, 1e-12);
}

TEST(Units, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), 3.14159265358979323846);
  EXPECT_DOUBLE_EQ(rad_to_deg(deg_to_rad(45.0)), 45.0);
}

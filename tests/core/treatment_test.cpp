#include <gtest/gtest.h>

#include "draftlab/core/error.hpp"
#include "draftlab/core/treatment.hpp"

using draftlab::InputError;
using draftlab::Treatment;

TEST(Treatment, WorkingDepthIsAttainedWhenMeasured) {
  Treatment t{.block = 1, .speed_kph = 3, .rake_deg = 60, .depth_cm = 25};
  EXPECT_DOUBLE_EQ(t.working_depth_cm(), 25.0);
  t.attained_depth_cm = 20.0;  // thesis Table 5.16: the 60 deg tine reached 20 cm of 25
  EXPECT_DOUBLE_EQ(t.working_depth_cm(), 20.0);
}

TEST(Treatment, ValidateNamesTheFieldAtFault) {
  Treatment t{.block = 1, .speed_kph = 3, .rake_deg = 60, .depth_cm = -5};
  try {
    draftlab::validate(t, "sheet.csv", 7);
    FAIL() << "negative depth accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "depth_cm");
    EXPECT_EQ(e.where().line, 7);
    EXPECT_NE(std::string(e.what()).find("sheet.csv:7"), std::string::npos);
  }
}

TEST(Treatment, KeyIgnoresBlockWhenAsked) {
  Treatment a{.block = 1, .speed_kph = 3, .rake_deg = 30, .depth_cm = 15};
  Treatment b = a;
  b.block = 4;
  EXPECT_NE(draftlab::treatment_key(a), draftlab::treatment_key(b));
  EXPECT_EQ(draftlab::treatment_key(a, true), draftlab::treatment_key(b, true));
  EXPECT_TRUE(a.same_levels(a));
  EXPECT_FALSE(a.same_levels(b));
}

#include "draftlab/models/asabe_d497.hpp"

#include <gtest/gtest.h>

#include "draftlab/core/error.hpp"

using namespace draftlab;
using namespace draftlab::models;

TEST(AsabeD497, ShippedTableHoldsTheNarrowTools) {
  // Source: data/models/asabe_d497_table1.csv (chisel 5 cm straight point A 91, B 5.4, C 0 [V]).
  const auto table = asabe_table();
  EXPECT_GE(table.size(), 8u);
  const auto chisel = find_asabe_implement(table, "chisel_straight_point_5cm");
  EXPECT_DOUBLE_EQ(chisel.a, 91.0);
  EXPECT_DOUBLE_EQ(chisel.b, 5.4);
  EXPECT_DOUBLE_EQ(chisel.c, 0.0);
  EXPECT_EQ(chisel.width_unit, "tools");
  for (const auto& i : table) EXPECT_DOUBLE_EQ(i.texture_factor[0], 1.0) << i.name;  // F1 = 1 by definition
  EXPECT_THROW(find_asabe_implement(table, "spade"), InputError);
}

TEST(AsabeD497, HandComputedDrafts) {
  // Source: hand computation of D = F_i (A + B S + C S^2) W T:
  // subsoiler narrow point, fine soil, 3 km/h, 25 cm: 1.0 (226 + 0 + 1.8 x 9) x 1 x 25 = 6055 N;
  // chisel 5 cm point, medium soil, 5 km/h, 20 cm: 0.85 (91 + 27 + 0) x 1 x 20 = 2006 N;
  // moldboard plow, coarse soil, 6 km/h, 1.2 m, 20 cm: 0.45 (652 + 5.1 x 36) 1.2 x 20 = 9024.48 N.
  const auto table = asabe_table();
  EXPECT_NEAR(asabe_draft_N(find_asabe_implement(table, "subsoiler_narrow_point"), 1, 3, 1, 25), 6055.0,
              1e-9);
  EXPECT_NEAR(asabe_draft_N(find_asabe_implement(table, "chisel_straight_point_5cm"), 2, 5, 1, 20), 2006.0,
              1e-9);
  EXPECT_NEAR(asabe_draft_N(find_asabe_implement(table, "moldboard_plow"), 3, 6, 1.2, 20), 9024.48, 1e-9);
}

TEST(AsabeD497, ModelUsesTheSoilTextureAndTheStandardsRange) {
  // Source: as above, 0.70 (226 + 1.8 x 25) x 40 = 7588 N for a medium soil at 5 km/h, 40 cm; range +-50 %.
  AsabeModel model("asabe", find_asabe_implement(asabe_table(), "subsoiler_narrow_point"));
  Soil soil;
  soil.texture_class = 2;
  Treatment t;
  t.speed_kph = 5;
  t.rake_deg = 60;
  t.depth_cm = 40;
  const auto p = model.predict(t, soil);
  EXPECT_NEAR(p.draft_kN, 7.588, 1e-12);
  EXPECT_NEAR(*p.draft_ci_low_kN, 3.794, 1e-12);
  EXPECT_NEAR(*p.draft_ci_high_kN, 11.382, 1e-12);
  soil.texture_class = 4;
  EXPECT_THROW(model.predict(t, soil), InputError);
}

TEST(AsabeD497, BadTableNamesLineAndColumn) {
  const std::string text =
      "implement,width_unit,A,B,C,F1,F2,F3,range_pct,confidence,source\n"
      "x,tools,91,5.4,0,1,0.85,0.65,50,V,s\n"
      "y,tools,lots,5.4,0,1,0.85,0.65,50,V,s\n";
  try {
    parse_asabe_table(text, "t.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().field, "A");
  }
}

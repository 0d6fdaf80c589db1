#include "draftlab/models/soil_file.hpp"

#include <gtest/gtest.h>

#include "draftlab/core/error.hpp"

using namespace draftlab;
using namespace draftlab::models;

TEST(SoilFile, DefaultsAreTheThesisSite) {
  // Source: thesis Table 5.1: wet bulk density 1322.5 kg/m3, cohesion 3 kPa, phi 10 deg, sandy clay
  // (fine); delta = 2/3 phi and no adhesion are this project's documented assumptions.
  const Soil s;
  EXPECT_DOUBLE_EQ(s.bulk_density_kg_per_m3, 1322.5);
  EXPECT_DOUBLE_EQ(s.cohesion_kPa, 3.0);
  EXPECT_DOUBLE_EQ(s.friction_angle_deg, 10.0);
  EXPECT_DOUBLE_EQ(s.soil_metal_friction_deg(), 20.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.adhesion_kPa, 0.0);
  EXPECT_EQ(s.texture_class, 1);
  // gamma = rho g = 1322.5 x 9.80665 N/m3
  EXPECT_NEAR(s.unit_weight_kN_per_m3(), 12.9693, 1e-4);
}

TEST(SoilFile, OverridesOnlyTheKeysGiven) {
  const auto s = parse_soil_csv(
      "# a refit\nkey,value\ncohesion_kPa,12.5\nfriction_angle_deg,24\nextra.critical_depth_cm,34\n",
      "soil.csv");
  EXPECT_DOUBLE_EQ(s.cohesion_kPa, 12.5);
  EXPECT_DOUBLE_EQ(s.friction_angle_deg, 24.0);
  EXPECT_DOUBLE_EQ(s.soil_metal_friction_deg(), 16.0);  // follows phi when not given
  EXPECT_DOUBLE_EQ(s.bulk_density_kg_per_m3, 1322.5);
  EXPECT_DOUBLE_EQ(s.extra.at("critical_depth_cm"), 34.0);
  const auto d = parse_soil_csv("key,value\nsoil_metal_friction_angle_deg,5\n", "soil.csv");
  EXPECT_DOUBLE_EQ(d.soil_metal_friction_deg(), 5.0);
}

namespace {
void expect_error_at(const std::string& text, long line, const std::string& field) {
  try {
    parse_soil_csv(text, "soil.csv");
    FAIL() << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "soil.csv");
    EXPECT_EQ(e.where().line, line) << text;
    EXPECT_EQ(e.where().field, field) << text;
  }
}
}  // namespace

TEST(SoilFile, BadInputNamesFileLineAndKey) {
  expect_error_at("key,value\ncohesion_kPa,3\ncohesion,4\n", 3, "key");
  expect_error_at("key,value\ncohesion_kPa,soft\n", 2, "value");
  expect_error_at("key,value\ncohesion_kPa,-1\n", 2, "cohesion_kPa");
  expect_error_at("key,value\nfriction_angle_deg,75\n", 2, "friction_angle_deg");
  expect_error_at("key,value\ntexture_class,2.5\n", 2, "texture_class");
  expect_error_at("key,value\nadhesion_kPa,1\nadhesion_kPa,2\n", 3, "key");
  EXPECT_THROW(parse_soil_csv("name,value\ncohesion_kPa,3\n", "soil.csv"), InputError);
}

// The bin's geometry without a simulation: the pass and its measuring stretch, the tine's reach,
// the STL cut at the symmetry plane.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "draftlab/scenario/soil_bin.hpp"

using namespace draftlab::scenario;

TEST(PassPlan, RearReachOfARakedBladeIsDepthCotRakePlusItsThickness) {
  // At a height d over the lowest point (the back edge, t cos(rake) below the tip) the working
  // face lies (d - t cos r) cot r behind the tip and the back face d cot r + t sin r: the back
  // face is the rearmost (tine.hpp's frame).
  for (double rake : {30.0, 45.0, 60.0, 75.0})
    for (double d : {0.15, 0.25, 0.40}) {
      const TineGeometry g = thesis_tine(rake);
      const double r = rake * std::numbers::pi / 180;
      EXPECT_NEAR(rear_reach_in_soil_m(make_tine(g), d), d / std::tan(r) + g.thickness_m * std::sin(r), 1e-12)
          << rake << " " << d;
    }
}

TEST(PassPlan, MeasuringStretchLiesInsideThePassAndTheToolInTheBin) {
  // For every thesis treatment at `fast`: the whole tool in the soil starts inside the bin (its
  // rearmost point in the soil at tine_start_x_m), the pass stops short of the far wall, and the
  // fixed stretch is a non-empty part of the travel late in the pass.
  const Fidelity f = fidelity_preset("fast");
  for (double rake : {30.0, 45.0, 60.0, 75.0})
    for (double d : {0.15, 0.25, 0.40}) {
      const double reach = rear_reach_in_soil_m(make_tine(thesis_tine(rake)), d);
      const PassPlan p = pass_plan(f, d, reach);
      EXPECT_NEAR(p.lead_start_x_m - reach, f.tine_start_x_m, 1e-12);
      EXPECT_GT(p.lead_start_x_m - reach, 0.0);
      EXPECT_LE(p.lead_end_x_m, f.bin_length_m - stop_before_end_m(f, d) + 1e-12);
      EXPECT_NEAR(p.travel_m, p.lead_end_x_m - p.lead_start_x_m, 1e-12);
      EXPECT_GT(p.measure_from_m, 0.0);
      EXPECT_GE(p.measure_from_m, 0.4 * p.travel_m);  // late: past the first part of the travel
      EXPECT_GT(p.measure_to_m, p.measure_from_m + 0.2);  // at least 20 cm of travel measured
      EXPECT_LE(p.measure_to_m, p.travel_m);
    }
}

TEST(PassPlan, StlCutAtTheMidPlaneKeepsTheHalfAndSplitsBladeFromShank) {
  // The parametric tine as an STL would give it: cut at y = 0, every vertex at y >= 0 and the
  // area of the faces kept is half the whole's (see Tine.SurfaceAreaOfAHalfIsHalfTheWhole); the
  // pieces above the working depth are the shank's.
  const Triangles whole = make_tine(thesis_tine(45));
  draftlab::dem::TriangleMesh mesh;
  mesh.vertices = whole.vertices;
  mesh.triangles = whole.triangles;
  const Triangles half = stl_tine_parts(mesh, 0.25, true);
  auto area = [](const Triangles& t) {
    double a = 0;
    for (const auto& tri : t.triangles)
      a += (t.vertices[tri[1]] - t.vertices[tri[0]]).cross(t.vertices[tri[2]] - t.vertices[tri[0]]).norm() / 2;
    return a;
  };
  for (const auto& v : half.vertices) EXPECT_GE(v.y(), 0.0);
  EXPECT_NEAR(area(half), area(whole) / 2, 1e-12);
  ASSERT_EQ(half.part.size(), half.triangles.size());
  double min_z = 1e9;
  for (const auto& v : whole.vertices) min_z = std::min(min_z, v.z());
  // Split at the surface 0.25 m over the lowest point: every piece lies on its part's side.
  for (std::size_t i = 0; i < half.triangles.size(); ++i)
    for (int k : half.triangles[i]) {
      const double h = half.vertices[static_cast<std::size_t>(k)].z() - min_z;
      if (half.part[i] == "blade") EXPECT_LE(h, 0.25 + 1e-12);
      else EXPECT_GE(h, 0.25 - 1e-12);
    }
}

TEST(PassPlan, EveryInputThatShapesAResultIsInItsKeyAndTheTineIsNotInTheBeds) {
  // The prediction's cache key holds describe(preset) (dem_model.cpp); the bed's describe_bed. A
  // change of the bin, walls, half, beds, tine or stretch must give another result key; the tine and
  // the stretch must not make another bed (every treatment reuses the soil's beds), the bin must.
  const Fidelity base = fidelity_preset("fast");
  using Change = void (*)(Fidelity&);
  const std::vector<std::pair<const char*, Change>> bed_changes = {
      {"bin_width_m", [](Fidelity& f) { f.bin_width_m = 0.4; }},
      {"bin_length_m", [](Fidelity& f) { f.bin_length_m = 2.0; }},
      {"frictionless_walls", [](Fidelity& f) { f.frictionless_walls = false; }},
      {"symmetric_half", [](Fidelity& f) { f.symmetric_half = true; }},
      {"bed_seed", [](Fidelity& f) { f.bed_seed = 1; }},
  };
  const std::vector<std::pair<const char*, Change>> pass_changes = {
      {"beds", [](Fidelity& f) { f.beds = 3; }},
      {"tine_thickness_m", [](Fidelity& f) { f.tine_thickness_m = 0.02; }},
      {"tine_blade_height_m", [](Fidelity& f) { f.tine_blade_height_m = 0.45; }},
      {"tine_shank_height_m", [](Fidelity& f) { f.tine_shank_height_m = 0.2; }},
      {"tine_start_whole_tool", [](Fidelity& f) { f.tine_start_whole_tool = false; }},
      {"measure_from_fraction", [](Fidelity& f) { f.measure_from_fraction = 0.4; }},
      {"measure_to_fraction", [](Fidelity& f) { f.measure_to_fraction = 0.9; }},
  };
  for (const auto& [name, change] : bed_changes) {
    Fidelity f = base;
    change(f);
    EXPECT_NE(describe_bed(f), describe_bed(base)) << name;
    EXPECT_NE(describe(f), describe(base)) << name;
  }
  for (const auto& [name, change] : pass_changes) {
    Fidelity f = base;
    change(f);
    EXPECT_EQ(describe_bed(f), describe_bed(base)) << name;
    EXPECT_NE(describe(f), describe(base)) << name;
  }
}

#include "draftlab/scenario/tine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "draftlab/core/error.hpp"

using namespace draftlab::scenario;

namespace {

Eigen::Vector3d normal(const Triangles& t, const std::array<int, 3>& tri) {
  const auto& a = t.vertices[tri[0]];
  return (t.vertices[tri[1]] - a).cross(t.vertices[tri[2]] - a).normalized();
}

}  // namespace

TEST(Tine, IsClosedWithConsistentOrientation) {
  // Every directed edge of a closed, consistently oriented surface appears once, and its
  // reverse once: the condition for the divergence-theorem volume below to be meaningful.
  const Triangles t = make_tine({.rake_deg = 30});
  std::map<std::pair<int, int>, int> edges;
  for (const auto& tri : t.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{tri[k], tri[(k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
}

TEST(Tine, VolumeIsBladePlusShank) {
  // Parallelepipeds: blade w t L, shank w t H (they overlap at the joint; each counted whole).
  const TineGeometry g{.width_m = 0.05, .rake_deg = 60, .thickness_m = 0.01, .blade_length_m = 0.2,
                       .shank_height_m = 0.3};
  EXPECT_NEAR(enclosed_volume_m3(make_tine(g)), 0.05 * 0.01 * 0.2 + 0.05 * 0.01 * 0.3, 1e-12);
}

TEST(Tine, WorkingFaceMakesTheRakeAngleWithTheHorizontal) {
  for (double rake : {30.0, 45.0, 60.0, 75.0, 90.0}) {
    const TineGeometry g{.rake_deg = rake, .shank_height_m = 0};
    const Triangles t = make_tine(g);
    // The working face's outward normal is (sin rake, 0, cos rake): the face's angle with the
    // horizontal equals the angle of its normal with the vertical.
    const double r = rake * std::numbers::pi / 180;
    int found = 0;
    for (const auto& tri : t.triangles) {
      const Eigen::Vector3d n = normal(t, tri);
      if ((n - Eigen::Vector3d(std::sin(r), 0, std::cos(r))).norm() < 1e-9) ++found;
    }
    EXPECT_EQ(found, 2) << rake;  // the face's two triangles
    EXPECT_NEAR(blade_height_m(g), g.blade_length_m * std::sin(r), 1e-12);
  }
}

TEST(Tine, TipIsTheLowestLeadingPointAndWidthIsCentred) {
  const TineGeometry g{.width_m = 0.05, .rake_deg = 45};
  const Triangles t = make_tine(g);
  double min_z = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (const auto& v : t.vertices) {
    min_z = std::min(min_z, v.z());
    max_x = std::max(max_x, v.x());
    min_y = std::min(min_y, v.y());
    max_y = std::max(max_y, v.y());
  }
  // The blade's back edge hangs below the tip by thickness * cos(rake) (the blade's thickness is
  // normal to the face); the tip edge is the leading point.
  EXPECT_NEAR(min_z, -g.thickness_m * std::cos(g.rake_deg * std::numbers::pi / 180), 1e-12);
  EXPECT_NEAR(max_x, 0.0, 1e-12);
  EXPECT_NEAR(min_y, -0.025, 1e-12);
  EXPECT_NEAR(max_y, 0.025, 1e-12);
}

TEST(Tine, BadGeometryNamesTheField) {
  try {
    make_tine({.rake_deg = 95});
    FAIL();
  } catch (const draftlab::InputError& e) {
    EXPECT_EQ(e.where().field, "rake_deg");
  }
  EXPECT_THROW(make_tine({.width_m = 0}), draftlab::InputError);
  EXPECT_THROW(make_tine({.thickness_m = -1}), draftlab::InputError);
}

TEST(Tine, DistanceIsNegativeInsideAndEuclideanOutside) {
  const TineGeometry g{.width_m = 0.05, .rake_deg = 90, .thickness_m = 0.01, .blade_length_m = 0.1,
                       .shank_height_m = 0.2};
  // Rake 90: the blade is the box x in [-0.01, 0], |y| <= 0.025, z in [0, 0.1]; the shank above it.
  EXPECT_NEAR(tine_distance_m(g, {-0.005, 0, 0.05}), -0.005, 1e-12);
  EXPECT_NEAR(tine_distance_m(g, {0.03, 0, 0.05}), 0.03, 1e-12);        // in front of the face
  EXPECT_NEAR(tine_distance_m(g, {0.03, 0.065, 0.05}), 0.05, 1e-12);    // 3-4-5 from the edge
  EXPECT_NEAR(tine_distance_m(g, {-0.005, 0, 0.25}), -0.005, 1e-12);    // inside the shank
}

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

namespace {

double surface_area(const Triangles& t) {
  double a = 0;
  for (const auto& tri : t.triangles)
    a += (t.vertices[tri[1]] - t.vertices[tri[0]]).cross(t.vertices[tri[2]] - t.vertices[tri[0]]).norm() / 2;
  return a;
}

}  // namespace

TEST(Tine, ThesisTinesAreRakedOverTheWholeWorkingDepth) {
  // The blade reaches 0.5 m up at every rake: over the thesis's deepest 40 cm (thesis 4.2.2) and
  // the soil heaped on it; the shank starts above it. Parts: the blade's and shank's 12 triangles.
  for (double rake : {30.0, 45.0, 60.0, 75.0}) {
    const TineGeometry g = thesis_tine(rake);
    EXPECT_NEAR(blade_height_m(g), 0.5, 1e-12) << rake;
    const Triangles t = make_tine(g);
    ASSERT_EQ(t.part.size(), t.triangles.size());
    int blade = 0, shank = 0;
    double shank_bottom = 1e9;
    for (std::size_t i = 0; i < t.triangles.size(); ++i) {
      blade += t.part[i] == "blade";
      shank += t.part[i] == "shank";
      if (t.part[i] == "shank")
        for (int k : t.triangles[i]) shank_bottom = std::min(shank_bottom, t.vertices[k].z());
    }
    EXPECT_EQ(blade, 12);
    EXPECT_EQ(shank, 12);
    EXPECT_GT(shank_bottom, 0.45) << rake;  // above the soil at 40 cm (bed 0.45-0.5 m)
  }
}

TEST(Tine, HalfTineIsClosedAndHalfTheVolume) {
  // Cut at the mid-plane y = 0: each parallelepiped keeps half its width, so half its volume.
  TineGeometry g = thesis_tine(45);
  const double whole = enclosed_volume_m3(make_tine(g));
  g.half = true;
  const Triangles h = make_tine(g);
  const SurfaceCheck c = check_surface(h.vertices, h.triangles);
  EXPECT_EQ(c.open_edges, 0);
  EXPECT_EQ(c.bad_edges, 0);
  EXPECT_NEAR(c.volume_m3, whole / 2, 1e-12);
  EXPECT_NEAR(c.box_min.y(), 0.0, 1e-15);
  EXPECT_NEAR(c.box_max.y(), 0.025, 1e-15);
}

TEST(Tine, SurfaceCheckCountsOpenEdgesAndRefusesMillimetresAndInsideOut) {
  Triangles t = make_tine(thesis_tine(60));
  auto refusal = [](const Triangles& s) {
    try {
      require_closed_tine_in_metres(s.vertices, s.triangles, "tine.stl");
    } catch (const draftlab::InputError& e) {
      EXPECT_EQ(e.where().file, "tine.stl");
      EXPECT_EQ(e.where().field, "--tine-stl");
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal(t), "accepted");
  // One triangle taken out leaves a hole bounded by its three edges.
  Triangles holed = t;
  holed.triangles.pop_back();
  EXPECT_EQ(check_surface(holed.vertices, holed.triangles).open_edges, 3);
  EXPECT_NE(refusal(holed).find("3 open edges"), std::string::npos) << refusal(holed);
  // The same tine drawn in millimetres: 0.05 m wide becomes 50.
  Triangles mm = t;
  for (auto& v : mm.vertices) v *= 1000;
  EXPECT_NE(refusal(mm).find("millimetres"), std::string::npos) << refusal(mm);
  // Every triangle turned: closed, but the volume comes out negative.
  Triangles inside_out = t;
  for (auto& tri : inside_out.triangles) std::swap(tri[1], tri[2]);
  EXPECT_NE(refusal(inside_out).find("inwards"), std::string::npos) << refusal(inside_out);
}

TEST(Tine, SurfaceAreaOfAHalfIsHalfTheWhole) {
  // A box centred on y = 0 cut there keeps one side face whole, loses the other, and keeps half of
  // the four faces crossing the plane: half the area (the cut face itself is not added).
  const TineGeometry g = thesis_tine(30);
  TineGeometry h = g;
  h.half = true;
  const Triangles half = make_tine(h);
  double cap = 0;  // make_tine's half closes itself on y = 0 with one face per box
  for (const auto& tri : half.triangles) {
    bool on_plane = true;
    for (int k : tri) on_plane = on_plane && std::abs(half.vertices[k].y()) < 1e-15;
    if (on_plane) cap += (half.vertices[tri[1]] - half.vertices[tri[0]]).cross(half.vertices[tri[2]] - half.vertices[tri[0]]).norm() / 2;
  }
  EXPECT_NEAR(surface_area(half) - cap, surface_area(make_tine(g)) / 2, 1e-12);
}

// Triangle meshes: STL input (ASCII and binary), contact on meshes against the plane wall, and
// loads on moving meshes.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <numbers>

#include "draftlab/core/error.hpp"
#include "support.hpp"

namespace draftlab::dem {
namespace {

using testing::make_system;
constexpr double kR = 0.004;

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "dem" / name;
}

void write_binary_stl(const std::filesystem::path& f, const TriangleMesh& m) {
  std::ofstream out(f, std::ios::binary);
  char header[80] = {};
  std::strncpy(header, "solid but binary", sizeof header);  // a binary file may start with "solid"
  out.write(header, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(m.triangles.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : m.triangles) {
    float rec[12] = {};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) rec[3 + 3 * k + c] = static_cast<float>(m.vertices[t[k]][c]);
    out.write(reinterpret_cast<const char*>(rec), 48);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

TEST(Stl, AsciiAndBinaryReadTheSameBoxWithSharedVertices) {
  const TriangleMesh box = make_box_surface({0, 0, 0}, {0.5, 0.25, 0.125});
  write_stl_ascii(temp("box_ascii.stl"), box);
  write_binary_stl(temp("box_binary.stl"), box);
  for (const char* name : {"box_ascii.stl", "box_binary.stl"}) {
    const TriangleMesh m = read_stl(temp(name));
    EXPECT_EQ(m.triangles.size(), 12u) << name;
    EXPECT_EQ(m.vertices.size(), 8u) << name;  // duplicates merged
  }
}

TEST(Stl, MalformedAsciiNamesFileAndLine) {
  {
    std::ofstream out(temp("bad.stl"));
    out << "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n";
  }
  try {
    read_stl(temp("bad.stl"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_NE(e.where().file.find("bad.stl"), std::string::npos);
    EXPECT_EQ(e.where().field, "vertex");
  }
  EXPECT_THROW(read_stl(temp("missing.stl")), InputError);
}

TEST(ClosestPoint, ReportsFaceEdgeAndVertexFeatures) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closest_point_on_triangle({0.2, 0.2, 1}, a, b, c).feature, 0);
  EXPECT_TRUE(closest_point_on_triangle({0.2, 0.2, 1}, a, b, c).point.isApprox(Vec3(0.2, 0.2, 0)));
  EXPECT_EQ(closest_point_on_triangle({0.5, -1, 0}, a, b, c).feature, 1);
  EXPECT_EQ(closest_point_on_triangle({1, 1, 0}, a, b, c).feature, 2);
  EXPECT_EQ(closest_point_on_triangle({-1, -1, 0}, a, b, c).feature, 4);
}

// A sphere dropped on a mesh floor must rebound exactly as on the equivalent plane, including on
// the diagonal edge shared by the floor's two triangles and on a vertex shared by four (one
// contact, not two or four).
double mesh_rebound(const Vec3& where, bool split_quad) {
  auto t = make_system({.restitution = 0.5, .static_friction = 0.3});
  TriangleMesh floor = make_rectangle(2, 0.0, {-0.05, -0.05, 0}, {0.05, 0.05, 0});
  if (split_quad) {  // four triangles meeting at the centre
    floor.vertices.push_back({0, 0, 0});
    floor.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  }
  t.system.add_mesh(floor, t.steel, {}, "floor");
  const BodyId b = t.system.add_sphere(where + Vec3(0, 0, kR + 1e-5), kR, t.soil, {0, 0, -0.5});
  t.system.set_time_step(0.02 * t.system.rayleigh_time_step());
  bool touched = false;
  for (int i = 0; i < 100000; ++i) {
    t.system.step();
    if (t.system.surface_contact_count() > 0) {
      touched = true;
      EXPECT_EQ(t.system.surface_contact_count(), 1u);
    } else if (touched) {
      break;
    }
  }
  return t.system.velocity(b).z() / 0.5;
}

TEST(MeshContact, FaceEdgeAndVertexImpactsReboundWithInputRestitution) {
  // Source: same Hertz-Mindlin restitution as the plane wall (contact_test).
  EXPECT_NEAR(mesh_rebound({0.02, -0.01, 0}, false), 0.5, 0.005);  // face
  EXPECT_NEAR(mesh_rebound({0.01, 0.01, 0}, false), 0.5, 0.005);   // on the shared diagonal
  EXPECT_NEAR(mesh_rebound({0, 0, 0}, true), 0.5, 0.005);          // on the shared centre vertex
}

// A sphere pressed 1 um onto the edge of a box (a convex edge shared by two triangles of the top
// and two of the side): one contact, with the Hertz force of R* = R, 4/3 E* sqrt(R) delta^3/2.
TEST(MeshContact, SphereOnConvexEdgeHasOneHertzContact) {
  auto u = make_system({.restitution = 0.3, .static_friction = 0.5});
  const int box = u.system.add_mesh(make_box_surface({-0.02, -0.02, -0.02}, {0.02, 0.02, 0}), u.steel, {}, "box");
  const double delta = 1e-6;
  const Vec3 n = Vec3(0, 1, 1).normalized();  // bisector of the top and side faces
  const BodyId b = u.system.add_sphere(Vec3(0.003, 0.02, 0) + (kR - delta) * n, kR, u.soil);
  u.system.set_prescribed_velocity(b, Vec3::Zero());
  u.system.set_time_step(0.2 * u.system.rayleigh_time_step());
  u.system.step();
  EXPECT_EQ(u.system.surface_contact_count(), 1u);
  const double E = u.system.coefficients(u.soil, u.steel).E_eff;
  const double f = 4.0 / 3.0 * E * std::sqrt(kR) * std::pow(delta, 1.5);
  EXPECT_TRUE((-u.system.surface_load(box).force).isApprox(f * n, 1e-6)) << u.system.surface_load(box).force.transpose();
}

// A sphere resting on a floor face and pressed against the top edge of a low step that is part
// of the same mesh (not a neighbour of the floor's triangles): two contacts, each with the Hertz
// force of R* = R, 4/3 E* sqrt(R) delta^3/2, along its own normal (floor: +z; edge: from the
// edge to the centre).
TEST(MeshContact, FaceContactKeepsAnEdgeOfAnotherPartOfTheMesh) {
  auto u = make_system({.restitution = 0.3, .static_friction = 0.5});
  TriangleMesh m = make_rectangle(2, 0.0, {-0.05, -0.05, 0}, {0.05, 0.05, 0});
  const double h = 0.5 * kR;  // step height
  const TriangleMesh step = make_box_surface({0, -0.02, 0}, {0.02, 0.02, h});
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), step.vertices.begin(), step.vertices.end());
  for (auto t : step.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const int mesh = u.system.add_mesh(m, u.steel, {}, "floor_and_step");
  const double delta = 1e-6;
  // Centre at height R - delta and at distance R - delta from the edge line x = 0, z = h.
  const double z = kR - delta;
  const double x = -std::sqrt((kR - delta) * (kR - delta) - (z - h) * (z - h));
  const BodyId b = u.system.add_sphere({x, 0, z}, kR, u.soil);
  u.system.set_prescribed_velocity(b, Vec3::Zero());
  u.system.set_time_step(0.2 * u.system.rayleigh_time_step());
  u.system.step();
  EXPECT_EQ(u.system.surface_contact_count(), 2u);
  const double E = u.system.coefficients(u.soil, u.steel).E_eff;
  const double f = 4.0 / 3.0 * E * std::sqrt(kR) * std::pow(delta, 1.5);
  const Vec3 n_edge = (Vec3(x, 0, z) - Vec3(0, 0, h)).normalized();
  const Vec3 expected = f * (Vec3::UnitZ() + n_edge);
  EXPECT_TRUE((-u.system.surface_load(mesh).force).isApprox(expected, 1e-6)) << u.system.surface_load(mesh).force.transpose();
}

// Per-triangle forces add up to the mesh's total, and a mesh moving at v pushes a sphere ahead.
TEST(MeshContact, MovingPlatePushesSphereAndTriangleForcesSumToTotal) {
  auto t = make_system({.restitution = 0.3, .static_friction = 0.3}, {0, 0, 0});
  TriangleMesh plate = make_rectangle(0, 0.0, {0, -0.01, -0.01}, {0, 0.01, 0.01});
  const int m = t.system.add_mesh(plate, t.steel, {.velocity = {0.2, 0, 0}}, "plate");
  const BodyId b = t.system.add_sphere({kR + 0.001, 0.001, 0.0005}, kR, t.soil);
  t.system.set_time_step(0.1 * t.system.rayleigh_time_step());
  double max_push = 0;
  for (int i = 0; i < 4000; ++i) {
    t.system.step();
    const SurfaceLoad& load = t.system.surface_load(m);
    Vec3 sum = Vec3::Zero();
    for (const Vec3& f : load.triangle_force) sum += f;
    ASSERT_TRUE(sum.isApprox(load.force, 1e-12) || load.force.norm() == 0);
    max_push = std::max(max_push, -load.force.x());
  }
  EXPECT_GT(max_push, 0.0);
  // After the impact the free sphere moves ahead of the plate, faster than it (e > 0).
  EXPECT_GT(t.system.velocity(b).x(), 0.2);
  EXPECT_NEAR(t.system.mesh(m)->vertices[0].x(), 0.2 * t.system.time_s(), 1e-12);
}

}  // namespace
}  // namespace draftlab::dem

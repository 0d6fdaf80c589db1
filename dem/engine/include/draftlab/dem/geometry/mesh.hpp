#pragma once
// Triangle meshes (tools, containers) and plane walls.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "draftlab/dem/types.hpp"

namespace draftlab::dem {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  void translate(const Vec3& d);
  void scale(double s);
};

// Reads ASCII or binary STL (detected from the content, not the name); identical vertices are
// merged. Throws InputError naming the file (and line for ASCII) on a malformed file.
TriangleMesh read_stl(const std::filesystem::path& path);
void write_stl_ascii(const std::filesystem::path& path, const TriangleMesh& mesh, const std::string& name = "mesh");

// An axis-aligned rectangle in the plane normal to axis (0=x,1=y,2=z) at offset, two triangles.
TriangleMesh make_rectangle(int axis, double offset, const Vec3& lo, const Vec3& hi);
// The closed surface of an axis-aligned box, 12 triangles.
TriangleMesh make_box_surface(const Vec3& lo, const Vec3& hi);

// An infinite plane wall: particles live on the side the normal points to.
struct Plane {
  Vec3 point;
  Vec3 normal;  // normalised on insertion
};

// Closest point of a triangle to p (Ericson, Real-Time Collision Detection 5.1.5) and which
// feature holds it: 0 face interior, 1..3 edge (v0v1, v1v2, v2v0), 4..6 vertex v0, v1, v2.
struct ClosestPoint {
  Vec3 point;
  int feature;
};
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace draftlab::dem

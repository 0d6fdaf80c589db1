#include "draftlab/scenario/tine.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "draftlab/core/error.hpp"

namespace draftlab::scenario {
namespace {

// A parallelepiped spanned by a, b, c from origin o, appended as 12 outward triangles.
// (a, b, c) must be right-handed.
void add_parallelepiped(Triangles& t, const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c, const std::string& part) {
  const int base = static_cast<int>(t.vertices.size());
  for (int k = 0; k < 8; ++k)
    t.vertices.push_back(o + ((k & 1) ? a : Eigen::Vector3d::Zero()) + ((k & 2) ? b : Eigen::Vector3d::Zero()) +
                         ((k & 4) ? c : Eigen::Vector3d::Zero()));
  // Corner k has bits (a, b, c). Each face as two counter-clockwise triangles seen from outside.
  const int faces[6][4] = {
      {0, 2, 3, 1},  // c = 0, normal -c
      {4, 5, 7, 6},  // c = 1, normal +c
      {0, 1, 5, 4},  // b = 0, normal -b
      {2, 6, 7, 3},  // b = 1, normal +b
      {0, 4, 6, 2},  // a = 0, normal -a
      {1, 3, 7, 5},  // a = 1, normal +a
  };
  for (const auto& f : faces) {
    t.triangles.push_back({base + f[0], base + f[1], base + f[2]});
    t.triangles.push_back({base + f[0], base + f[2], base + f[3]});
    t.part.push_back(part);
    t.part.push_back(part);
  }
}

void require_positive(double v, const char* field) {
  if (!(v > 0) || !std::isfinite(v))
    throw InputError({.field = field}, std::string(field) + " must be positive, got " + std::to_string(v));
}

}  // namespace

double blade_height_m(const TineGeometry& g) {
  return g.blade_length_m * std::sin(g.rake_deg * std::numbers::pi / 180.0);
}

Triangles make_tine(const TineGeometry& g) {
  require_positive(g.width_m, "width_m");
  require_positive(g.thickness_m, "thickness_m");
  require_positive(g.blade_length_m, "blade_length_m");
  if (g.shank_height_m < 0 || !std::isfinite(g.shank_height_m))
    throw InputError({.field = "shank_height_m"}, "shank_height_m must not be negative");
  if (!(g.rake_deg > 0 && g.rake_deg <= 90))
    throw InputError({.field = "rake_deg"}, "rake angle must lie in (0, 90] deg, got " + std::to_string(g.rake_deg));
  const double rake = g.rake_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d up_face(-std::cos(rake), 0, std::sin(rake));  // along the face, tip to top
  const Eigen::Vector3d into(-std::sin(rake), 0, -std::cos(rake));    // from the face into the blade
  const Eigen::Vector3d across(0, g.half ? g.width_m / 2 : g.width_m, 0);
  const Eigen::Vector3d o(0, g.half ? 0.0 : -g.width_m / 2, 0);
  Triangles t;
  // (across, into, up_face) is right-handed: across x into points along +up_face. The face
  // with into = 0 is the working face, through the tip edge on the y axis.
  add_parallelepiped(t, o, across, into * g.thickness_m, up_face * g.blade_length_m, "blade");
  if (g.shank_height_m > 0) {
    // The shank stands on the blade's top, its front face flush with the top of the working face.
    const Eigen::Vector3d top = o + up_face * g.blade_length_m;
    add_parallelepiped(t, top - Eigen::Vector3d(g.thickness_m, 0, 0), Eigen::Vector3d(g.thickness_m, 0, 0), across,
                       Eigen::Vector3d(0, 0, g.shank_height_m), "shank");
  }
  return t;
}

namespace {

// Signed distance to a box with corner o and orthogonal edge vectors a, b, c.
double box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& o, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d centre = o + (a + b + c) / 2;
  const Eigen::Vector3d e[3] = {a.normalized(), b.normalized(), c.normalized()};
  const double h[3] = {a.norm() / 2, b.norm() / 2, c.norm() / 2};
  Eigen::Vector3d q;
  for (int k = 0; k < 3; ++k) q[k] = std::abs((p - centre).dot(e[k])) - h[k];
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace

double tine_distance_m(const TineGeometry& g, const Eigen::Vector3d& p) {
  const double rake = g.rake_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d up_face(-std::cos(rake), 0, std::sin(rake));
  const Eigen::Vector3d into(-std::sin(rake), 0, -std::cos(rake));
  const Eigen::Vector3d across(0, g.half ? g.width_m / 2 : g.width_m, 0);
  const Eigen::Vector3d o(0, g.half ? 0.0 : -g.width_m / 2, 0);
  double d = box_distance(p, o, across, into * g.thickness_m, up_face * g.blade_length_m);
  if (g.shank_height_m > 0) {
    const Eigen::Vector3d top = o + up_face * g.blade_length_m;
    d = std::min(d, box_distance(p, top - Eigen::Vector3d(g.thickness_m, 0, 0), Eigen::Vector3d(g.thickness_m, 0, 0),
                                 across, Eigen::Vector3d(0, 0, g.shank_height_m)));
  }
  return d;
}

double enclosed_volume_m3(const Triangles& t) {
  double v = 0;
  for (const auto& tri : t.triangles) {
    const auto& a = t.vertices[static_cast<std::size_t>(tri[0])];
    const auto& b = t.vertices[static_cast<std::size_t>(tri[1])];
    const auto& c = t.vertices[static_cast<std::size_t>(tri[2])];
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TineGeometry thesis_tine(double rake_deg, double width_m, double blade_height, double shank_height_m,
                         double thickness_m) {
  TineGeometry g;
  g.width_m = width_m;
  g.rake_deg = rake_deg;
  g.thickness_m = thickness_m;
  const double s = std::sin(rake_deg * std::numbers::pi / 180.0);
  g.blade_length_m = s > 0 ? blade_height / s : blade_height;  // make_tine refuses the rake
  g.shank_height_m = shank_height_m;
  return g;
}

SurfaceCheck check_surface(const std::vector<Eigen::Vector3d>& vertices,
                           const std::vector<std::array<int, 3>>& triangles) {
  SurfaceCheck c;
  // Each undirected edge of a closed, consistently oriented surface is used twice, once in each
  // direction.
  std::map<std::pair<int, int>, std::pair<int, int>> uses;  // (lo, hi) -> (lo->hi, hi->lo)
  for (const auto& tri : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = tri[static_cast<std::size_t>(k)], b = tri[static_cast<std::size_t>((k + 1) % 3)];
      auto& u = uses[{std::min(a, b), std::max(a, b)}];
      (a < b ? u.first : u.second) += 1;
    }
  for (const auto& [edge, u] : uses) {
    if (u.first + u.second == 1) ++c.open_edges;
    else if (u.first != 1 || u.second != 1) ++c.bad_edges;
  }
  if (!vertices.empty()) c.box_min = c.box_max = vertices.front();
  for (const auto& v : vertices) c.box_min = c.box_min.cwiseMin(v), c.box_max = c.box_max.cwiseMax(v);
  Triangles t{vertices, triangles, {}};
  c.volume_m3 = enclosed_volume_m3(t);
  return c;
}

void require_closed_tine_in_metres(const std::vector<Eigen::Vector3d>& vertices,
                                   const std::vector<std::array<int, 3>>& triangles, const std::string& file) {
  const SurfaceCheck c = check_surface(vertices, triangles);
  const InputLocation where{.file = file, .field = "--tine-stl"};
  std::ostringstream box;
  const Eigen::Vector3d size = c.box_max - c.box_min;
  box << size.x() << " x " << size.y() << " x " << size.z();
  if (c.open_edges > 0 || c.bad_edges > 0)
    throw InputError(where, "the tine surface is not closed: " + std::to_string(c.open_edges) +
                                " open edges (used by one triangle) and " + std::to_string(c.bad_edges) +
                                " edges used by more than two triangles or twice the same way");
  const double largest = size.maxCoeff();
  if (largest > 3.0)
    throw InputError(where, "the tine is " + box.str() + " m across: not in metres (millimetres? scale it by 0.001)");
  if (largest < 0.02)
    throw InputError(where, "the tine is " + box.str() + " m across: too small for a tine in metres");
  if (!(c.volume_m3 > 0))
    throw InputError(where, "the tine surface encloses a volume of " + std::to_string(c.volume_m3) +
                                " m3: its triangles face inwards (turn them counter-clockwise seen from outside)");
}

}  // namespace draftlab::scenario

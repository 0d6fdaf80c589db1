#include "draftlab/dem/clump.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numbers>

#include "draftlab/core/error.hpp"

namespace draftlab::dem {
namespace {

struct MassProperties {
  double mass = 0;
  double volume = 0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();  // about the centre of mass
};

// Composite body of whole spheres: parallel axis theorem on each 2/5 m r^2.
MassProperties sum_of_spheres(const std::vector<ClumpSphere>& s, double rho) {
  MassProperties p;
  for (const auto& sp : s) {
    const double v = 4.0 / 3.0 * std::numbers::pi * sp.radius * sp.radius * sp.radius;
    p.volume += v;
    p.mass += rho * v;
    p.com += rho * v * sp.position;
  }
  p.com /= p.mass;
  for (const auto& sp : s) {
    const double m = rho * 4.0 / 3.0 * std::numbers::pi * sp.radius * sp.radius * sp.radius;
    const Vec3 d = sp.position - p.com;
    p.inertia += Mat3::Identity() * (0.4 * m * sp.radius * sp.radius) +
                 m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return p;
}

// Midpoint quadrature of the union on a regular grid over the bounding box.
MassProperties union_volume(const std::vector<ClumpSphere>& s, double rho, int n) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& sp : s) {
    lo = lo.cwiseMin(sp.position - Vec3::Constant(sp.radius));
    hi = hi.cwiseMax(sp.position + Vec3::Constant(sp.radius));
  }
  const Vec3 h = (hi - lo) / n;
  const double dv = h.x() * h.y() * h.z();
  double vol = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();  // sum of x x^T dv
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 x = lo + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        const bool inside = std::any_of(s.begin(), s.end(), [&](const ClumpSphere& sp) {
          return (x - sp.position).squaredNorm() <= sp.radius * sp.radius;
        });
        if (!inside) continue;
        vol += dv;
        first += dv * x;
        second += dv * x * x.transpose();
      }
  MassProperties p;
  p.volume = vol;
  p.mass = rho * vol;
  p.com = first / vol;
  const Mat3 c = rho * (second - vol * p.com * p.com.transpose());  // second moment about the com
  p.inertia = c.trace() * Mat3::Identity() - c;
  return p;
}

}  // namespace

ClumpTemplate make_clump(const std::vector<ClumpSphere>& spheres, double rho, ClumpMass mode, int grid) {
  if (spheres.empty()) throw InputError({.field = "spheres"}, "a clump needs at least one sphere");
  for (const auto& s : spheres)
    if (!(s.radius > 0)) throw InputError({.field = "radius"}, "clump sphere radius must be > 0");
  if (!(rho > 0)) throw InputError({.field = "density_kg_per_m3"}, "clump density must be > 0");
  const MassProperties p = mode == ClumpMass::sum_of_spheres ? sum_of_spheres(spheres, rho)
                                                             : union_volume(spheres, rho, grid);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  Mat3 axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  ClumpTemplate t;
  t.mass_kg = p.mass;
  t.volume_m3 = p.volume;
  t.principal_inertia = eig.eigenvalues();
  t.principal_frame = Quat(axes);
  t.centre_of_mass = p.com;
  for (const auto& s : spheres) t.spheres.push_back({axes.transpose() * (s.position - p.com), s.radius});
  return t;
}

}  // namespace draftlab::dem

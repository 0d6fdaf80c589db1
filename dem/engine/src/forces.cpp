// The force loop, race-free and independent of the thread count: pass 1 evaluates every listed
// contact once and stores its result with the contact; pass 2 gathers, per sphere, in a fixed
// order (forward pairs, reverse pairs, surfaces). No thread ever writes another sphere's force,
// and floating-point sums run in the same order on 1 or N threads, so the results are bitwise equal.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "draftlab/dem/contact/model.hpp"
#include "system_impl.hpp"

namespace draftlab::dem {
namespace {

// Elastic energy stored in a Hertz contact: integral of 4/3 E* sqrt(R) d^3/2 = 2/5 Fn delta.
double hertz_energy(const PairCoefficients& c, double r_eff, double delta) {
  if (delta <= 0) return 0;
  return 0.4 * contact::hertz_elastic_force(c.E_eff, r_eff, std::sqrt(r_eff * delta)) * delta;
}

[[noreturn]] void blow_up(long step, double time, const std::string& what) {
  std::ostringstream m;
  m << "simulation unstable at step " << step << " (t = " << time << " s): " << what
    << "; reduce the time step, or check stiffness, velocities and the initial overlaps";
  throw InstabilityError(m.str());
}

}  // namespace

void System::Impl::compute_forces() {
  Spheres& S = spheres;
  Pairs& P = pairs;
  SurfaceContacts& C = contacts;
  const std::size_t nm = materials.size();
  const PairCoefficients* tab = table.data();
  const long n = static_cast<long>(S.size());
  const double h = dt;
  double max_ratio = 0;
  long n_active = 0, n_surface = 0;

  // Pass 1a: sphere-sphere.
#pragma omp parallel for schedule(static) reduction(max : max_ratio) reduction(+ : n_active) num_threads(threads()) if (n > settings.parallel_threshold)
  for (long i = 0; i < n; ++i) {
    const Vec3 xi = S.x[i];
    const double ri = S.radius[i];
    const std::uint16_t mi = S.material[i];
    for (std::uint32_t p = P.begin[i]; p < P.begin[i + 1]; ++p) {
      const std::uint32_t j = P.second[p];
      const Vec3 d = xi - S.x[j];
      const double rj = S.radius[j];
      const double sum = ri + rj;
      const double dist2 = d.squaredNorm();
      const PairCoefficients& c = tab[mi * nm + S.material[j]];
      if (dist2 > sum * sum && !P.touching[p]) {
        // Not touching: the common case, kept cheap.
        if (P.active[p]) {
          P.active[p] = 0;
          P.shear[p].setZero();
          P.roll[p].setZero();
        }
        continue;
      }
      const double dist = std::sqrt(dist2);
      contact::Geometry g;
      g.n = d / dist;
      g.overlap = sum - dist;
      g.r_eff = ri * rj / sum;
      const double inv_m = S.inv_mass[i] + S.inv_mass[j];
      g.m_eff = inv_m > 0 ? 1.0 / inv_m : 1e300;
      g.arm_i = ri - 0.5 * g.overlap;
      g.arm_j = rj - 0.5 * g.overlap;
      g.omega_i = S.w[i];
      g.omega_j = S.w[j];
      g.v_rel = (S.v[i] - g.arm_i * S.w[i].cross(g.n)) - (S.v[j] + g.arm_j * S.w[j].cross(g.n));
      g.sjkr_area = c.cohesion == Cohesion::sjkr && g.overlap > 0 ? contact::sjkr_area_spheres(dist, ri, rj) : 0.0;
      const contact::Result r = contact::evaluate(c, g, {&P.shear[p], &P.roll[p], &P.touching[p]}, h);
      P.active[p] = r.active;
      if (!r.active) continue;
      ++n_active;
      max_ratio = std::max(max_ratio, g.overlap / std::min(ri, rj));
      P.force[p] = r.force_i;
      P.torque_i[p] = r.torque_i - g.arm_i * g.n.cross(r.force_i);
      P.torque_j[p] = r.torque_j - g.arm_j * g.n.cross(r.force_i);
      P.elastic_energy[p] = hertz_energy(c, g.r_eff, g.overlap);
    }
  }

  // Pass 1b: sphere-surface. A sphere touching several triangles of one mesh: face contacts win;
  // without one, coincident edge or vertex contacts (a shared edge seen from both triangles)
  // count once. Edge/vertex contacts next to a face contact belong to the same flat patch.
#pragma omp parallel for schedule(dynamic, 64) reduction(max : max_ratio) reduction(+ : n_surface) num_threads(threads()) if (n > settings.parallel_threshold)
  for (long i = 0; i < n; ++i) {
    const std::uint32_t k1 = C.begin[i + 1];
    const Vec3 xi = S.x[i];
    const double ri = S.radius[i];
    const std::uint16_t mi = S.material[i];
    for (std::uint32_t k = C.begin[i]; k < k1;) {
      const std::uint32_t f = C.surface[k];
      std::uint32_t kend = k;
      while (kend < k1 && C.surface[kend] == f) ++kend;
      const Surface& s = surfaces[f];
      const PairCoefficients& c = tab[mi * nm + s.material];
      const double gap = c.cohesion == Cohesion::jkr ? -contact::jkr_critical_overlap(c.E_eff, ri, c.gamma) : 0.0;
      bool face_contact = false;
      for (std::uint32_t q = k; q < kend; ++q) {
        if (s.is_mesh) {
          const auto& t = s.mesh.triangles[C.element[q]];
          const ClosestPoint cp =
              closest_point_on_triangle(xi, s.mesh.vertices[t[0]], s.mesh.vertices[t[1]], s.mesh.vertices[t[2]]);
          C.closest[q] = cp.point;
          C.feature[q] = static_cast<std::uint8_t>(cp.feature);
          const double reach = ri + gap;
          if (cp.feature == 0 && (xi - cp.point).squaredNorm() < reach * reach) face_contact = true;
        } else {
          C.closest[q] = xi - (xi - s.plane.point).dot(s.plane.normal) * s.plane.normal;
          C.feature[q] = 0;
        }
      }
      for (std::uint32_t q = k; q < kend; ++q) {
        contact::History hist{&C.shear[q], &C.roll[q], &C.touching[q]};
        bool keep = true;
        if (s.is_mesh) {
          keep = C.feature[q] == 0 || !face_contact;
          // The same point reached through two triangles (a shared edge or vertex, where rounding
          // may call either side a face) is one contact.
          for (std::uint32_t e = k; keep && e < q; ++e)
            if (C.active[e] && (C.closest[e] - C.closest[q]).squaredNorm() < 1e-18 * ri * ri) keep = false;
        }
        const Vec3 d = xi - C.closest[q];
        const double dist = s.is_mesh ? d.norm() : (xi - s.plane.point).dot(s.plane.normal);
        const double overlap = ri - dist;
        if (!keep || (s.is_mesh && dist <= 0) || (overlap <= 0 && !C.touching[q])) {
          contact::forget(hist);
          C.active[q] = 0;
          continue;
        }
        contact::Geometry g;
        g.n = s.is_mesh ? Vec3(d / dist) : s.plane.normal;
        g.overlap = overlap;
        g.r_eff = ri;
        g.m_eff = S.inv_mass[i] > 0 ? 1.0 / S.inv_mass[i] : 1e300;
        g.arm_i = ri - 0.5 * overlap;
        g.arm_j = 0;
        g.omega_i = S.w[i];
        g.omega_j = s.motion.angular_velocity;
        const Vec3 wall_v = s.motion.velocity + s.motion.angular_velocity.cross(C.closest[q] - s.motion.pivot);
        g.v_rel = S.v[i] - g.arm_i * S.w[i].cross(g.n) - wall_v;
        g.sjkr_area = c.cohesion == Cohesion::sjkr && overlap > 0 ? contact::sjkr_area_wall(ri, overlap) : 0.0;
        const contact::Result r = contact::evaluate(c, g, hist, h);
        C.active[q] = r.active;
        if (!r.active) continue;
        ++n_surface;
        max_ratio = std::max(max_ratio, overlap / ri);
        C.force[q] = r.force_i;
        C.torque[q] = r.torque_i - g.arm_i * g.n.cross(r.force_i);
        C.point[q] = xi - g.arm_i * g.n;
        C.elastic_energy[q] = hertz_energy(c, g.r_eff, overlap);
      }
      k = kend;
    }
  }

  // Pass 2: gather per sphere in a fixed order.
#pragma omp parallel for schedule(static) num_threads(threads()) if (n > settings.parallel_threshold)
  for (long i = 0; i < n; ++i) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::uint32_t p = P.begin[i]; p < P.begin[i + 1]; ++p)
      if (P.active[p]) f += P.force[p], t += P.torque_i[p];
    for (std::uint32_t r = P.rev_begin[i]; r < P.rev_begin[i + 1]; ++r) {
      const std::uint32_t p = P.rev_pair[r];
      if (P.active[p]) f -= P.force[p], t += P.torque_j[p];
    }
    for (std::uint32_t k = C.begin[i]; k < C.begin[i + 1]; ++k)
      if (C.active[k]) f += C.force[k], t += C.torque[k];
    S.force[i] = f;
    S.torque[i] = t;
  }

  // Bodies: a sphere is its own body; a clump sums its spheres' forces and moments.
  Bodies& B = bodies;
  const long nb = static_cast<long>(B.size());
#pragma omp parallel for schedule(static) num_threads(threads()) if (n > settings.parallel_threshold)
  for (long b = 0; b < nb; ++b) {
    const std::uint32_t s0 = B.sphere_begin[b];
    if (B.kind[b] == kBodySphere) {
      B.force[b] = S.force[s0];
      B.torque[b] = S.torque[s0];
      continue;
    }
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::uint32_t s = s0; s < s0 + B.sphere_count[b]; ++s) {
      f += S.force[s];
      t += S.torque[s] + S.lever[s].cross(S.force[s]);
    }
    B.force[b] = f;
    B.torque[b] = t;
  }

  // Loads on walls and meshes, summed serially in list order (deterministic).
  for (auto& s : surfaces) {
    s.load.force.setZero();
    s.load.torque.setZero();
    s.load.contacts = 0;
    std::fill(s.load.triangle_force.begin(), s.load.triangle_force.end(), Vec3::Zero());
  }
  for (long i = 0; i < n; ++i)
    for (std::uint32_t k = C.begin[i]; k < C.begin[i + 1]; ++k) {
      if (!C.active[k]) continue;
      Surface& s = surfaces[C.surface[k]];
      s.load.force -= C.force[k];
      s.load.torque -= (C.point[k] - s.motion.pivot).cross(C.force[k]);
      ++s.load.contacts;
      if (s.is_mesh) s.load.triangle_force[C.element[k]] -= C.force[k];
    }

  max_overlap = max_ratio;
  active_pairs = static_cast<std::size_t>(n_active);
  active_surface = static_cast<std::size_t>(n_surface);
  forces_valid = true;
  if (!(max_ratio <= settings.overlap_limit)) {
    std::ostringstream m;
    m << "an overlap reached " << max_ratio * 100 << " % of the smaller radius (limit "
      << settings.overlap_limit * 100 << " %)";
    blow_up(steps, time, m.str());
  }
}

// Called after each step by System::step: a speed above the limit means energy has blown up.
void check_speeds(const Bodies& B, double limit, long step, double time, int threads, long parallel_threshold) {
  const long n = static_cast<long>(B.size());
  double max2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max2) num_threads(threads) if (n > parallel_threshold)
  for (long b = 0; b < n; ++b) max2 = std::max(max2, B.v[b].squaredNorm());
  if (!(max2 <= limit * limit)) {
    std::ostringstream m;
    m << "a body reached " << std::sqrt(max2) << " m/s (limit " << limit << " m/s)";
    blow_up(step, time, m.str());
  }
}

}  // namespace draftlab::dem

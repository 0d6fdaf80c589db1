// The force pass, race-free and independent of the thread count. Each thread owns whole blocks
// of spheres (system_impl.hpp, Pairs); for each sphere it starts from the reactions its in-block
// reverse pairs have already added, evaluates the sphere's forward pairs (second > first) and
// its surface contacts, in list order, into that running sum, and adds each in-block pair's
// reaction to the second sphere's running sum in the block scratch; a pair that crosses blocks
// stores its reaction with the pair for the per-body phase (stepper.cpp) to subtract. Every
// sphere's sum thus runs in one fixed order whatever the number of threads, and no thread
// writes another thread's sums: results are bitwise equal on 1 and N threads.
#include <algorithm>
#include <cmath>

#include "draftlab/dem/contact/model.hpp"
#include "system_impl.hpp"

namespace draftlab::dem {

DRAFTLAB_DEM_KERNEL void System::Impl::contacts_range(long k0, long k1, Vec3* acc, PhaseStats& st) {
  Spheres& S = spheres;
  Pairs& P = pairs;
  SurfaceContacts& C = contacts;
  const std::size_t nm = materials.size();
  const PairCoefficients* tab = table.data();
  const double h = dt;
  double max_ratio = 0;
  double max_rate = 0;
  long n_active = 0, n_surface = 0;
  Vec3* const acc_f = acc;
  Vec3* const acc_t = acc + P.largest_block;
  for (long blk = k0; blk < k1; ++blk) {
    const std::uint32_t b0 = P.block_begin[blk], b1 = P.block_begin[blk + 1];
    std::fill(acc_f, acc_f + (b1 - b0), Vec3::Zero());
    std::fill(acc_t, acc_t + (b1 - b0), Vec3::Zero());
    for (std::uint32_t i = b0; i < b1; ++i) {
      const Vec3 xi = S.x[i];
      const Vec3 vi = S.v[i];
      const Vec3 wi = S.w[i];
      const double ri = S.radius[i];
      const double inv_mi = S.inv_mass[i];
      const std::uint16_t mi = S.material[i];
      // The reactions of its in-block reverse pairs come first.
      Vec3 f = acc_f[i - b0], t = acc_t[i - b0];

      // Sphere-sphere, forward pairs.
      const std::uint32_t p1 = P.begin[i + 1];
      for (std::uint32_t p = P.begin[i]; p < p1; ++p) {
        const std::uint32_t j = P.second[p];
        const bool crossing = j >= b1;
        const Vec3 d = xi - S.x[j];
        const double rj = S.radius[j];
        const double sum = ri + rj;
        const double dist2 = d.squaredNorm();
        if (dist2 > sum * sum && !P.touching[p]) {
          // Not touching: the common case, kept cheap.
          if (P.active[p]) {
            P.active[p] = 0;
            contact::History hist = P.at(p);
            contact::forget(hist);
            if (crossing) P.reaction[P.cross_slot[p]] = {Vec3::Zero(), Vec3::Zero()};
          }
          continue;
        }
        const PairCoefficients& c = tab[mi * nm + S.material[j]];
        const double dist = std::sqrt(dist2);
        const double inv_dist = 1.0 / dist;
        contact::Geometry g;
        g.n = d * inv_dist;
        g.overlap = sum - dist;
        // R* = ri rj / (ri + rj) and m* = 1 / (1/mi + 1/mj) with one division.
        const double inv_m = inv_mi + S.inv_mass[j];
        if (inv_m > 0) {
          const double q = 1.0 / (sum * inv_m);
          g.r_eff = ri * rj * inv_m * q;
          g.m_eff = sum * q;
        } else {
          g.r_eff = ri * rj / sum;
          g.m_eff = 1e300;
        }
        g.arm_i = ri - 0.5 * g.overlap;
        g.arm_j = rj - 0.5 * g.overlap;
        g.omega_i = wi;
        g.omega_j = S.w[j];
        g.v_rel = (vi - g.arm_i * wi.cross(g.n)) - (S.v[j] + g.arm_j * g.omega_j.cross(g.n));
        g.wall = false;
        g.radius_i = ri;
        g.radius_j = rj;
        g.dist = dist;
        g.inv_dist = inv_dist;
        const contact::Result r = contact::evaluate(c, g, P.at(p), h);
        if (!r.active) {
          if (P.active[p]) {
            P.active[p] = 0;
            if (crossing) P.reaction[P.cross_slot[p]] = {Vec3::Zero(), Vec3::Zero()};
          }
          continue;
        }
        P.active[p] = 1;
        ++n_active;
        max_rate = std::max(max_rate, 2 * r.tangential_stiffness * std::max(inv_mi, S.inv_mass[j]));
        const double r_min = std::min(ri, rj);
        if (g.overlap > max_ratio * r_min) max_ratio = g.overlap / r_min;  // divides only when it grows
        f += r.force_i;
        t += r.torque_i - g.arm_i * g.n.cross(r.force_i);
        const Vec3 torque_j = r.torque_j - g.arm_j * g.n.cross(r.force_i);
        if (!crossing) {
          acc_f[j - b0] -= r.force_i;
          acc_t[j - b0] += torque_j;
        } else {
          P.reaction[P.cross_slot[p]] = {r.force_i, torque_j};
        }
        P.overlap[p] = g.overlap;
      }

      // Sphere-surface. A sphere touching several triangles of one mesh: an edge or vertex contact
      // whose point lies on a triangle the sphere touches on its face is that face's boundary seen
      // from a neighbour (a shared edge or vertex) and is dropped; any other edge or vertex (a step,
      // the rim of another part of the mesh) is a contact of its own. Coincident edge or vertex
      // contacts (a shared edge seen from both triangles) count once.
      const std::uint32_t c1 = C.begin[i + 1];
      for (std::uint32_t k = C.begin[i]; k < c1;) {
        const std::uint32_t fs = C.surface[k];
        std::uint32_t kend = k;
        while (kend < c1 && C.surface[kend] == fs) ++kend;
        const Surface& s = surfaces[fs];
        const PairCoefficients& c = tab[mi * nm + s.material];
        const double gap = s.is_mesh ? contact::reach(c, ri) : 0.0;  // only a mesh's contacts look at it
        bool face_contact = false;
        for (std::uint32_t q = k; q < kend; ++q) {
          if (s.is_mesh) {
            const auto& tri = s.mesh.triangles[C.element[q]];
            const ClosestPoint cp = closest_point_on_triangle(
                xi, s.mesh.vertices[tri[0]], s.mesh.vertices[tri[1]], s.mesh.vertices[tri[2]]);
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
          contact::History hist = C.at(q);
          bool keep = true;
          if (s.is_mesh) {
            if (C.feature[q] != 0 && face_contact) {
              const double reach = ri + gap;
              for (std::uint32_t e = k; keep && e < kend; ++e) {
                if (C.feature[e] != 0 || (xi - C.closest[e]).squaredNorm() >= reach * reach) continue;
                const auto& tri = s.mesh.triangles[C.element[e]];
                const Vec3 on = closest_point_on_triangle(C.closest[q], s.mesh.vertices[tri[0]],
                                                          s.mesh.vertices[tri[1]], s.mesh.vertices[tri[2]])
                                    .point;
                if ((on - C.closest[q]).squaredNorm() < 1e-18 * ri * ri) keep = false;
              }
            }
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
          g.m_eff = inv_mi > 0 ? 1.0 / inv_mi : 1e300;
          g.arm_i = ri - 0.5 * overlap;
          g.arm_j = 0;
          g.omega_i = wi;
          g.omega_j = s.motion.angular_velocity;
          const Vec3 wall_v =
              s.motion.velocity + s.motion.angular_velocity.cross(C.closest[q] - s.motion.pivot);
          g.v_rel = vi - g.arm_i * wi.cross(g.n) - wall_v;
          g.wall = true;
          g.radius_i = ri;
          g.radius_j = 0;
          g.dist = dist;
          g.inv_dist = 0;
          const contact::Result r = contact::evaluate(c, g, hist, h);
          C.active[q] = r.active;
          if (!r.active) continue;
          ++n_surface;
          max_rate = std::max(max_rate, 2 * r.tangential_stiffness * inv_mi);
          if (overlap > max_ratio * ri) max_ratio = overlap / ri;
          C.force[q] = r.force_i;
          C.torque[q] = r.torque_i - g.arm_i * g.n.cross(r.force_i);
          C.point[q] = xi - g.arm_i * g.n;
          C.overlap[q] = overlap;
          f += C.force[q];
          t += C.torque[q];
        }
        k = kend;
      }
      S.force[i] = f;
      S.torque[i] = t;
    }
  }
  st.max_overlap_ratio = std::max(st.max_overlap_ratio, max_ratio);
  st.max_tangential_rate = std::max(st.max_tangential_rate, max_rate);
  st.active_pairs += n_active;
  st.active_surface += n_surface;
}

// Loads on walls and meshes, summed in list order (deterministic), when asked for.
void System::Impl::surface_loads() {
  const SurfaceContacts& C = contacts;
  for (auto& s : surfaces) {
    s.load.force.setZero();
    s.load.torque.setZero();
    s.load.contacts = 0;
    std::fill(s.load.triangle_force.begin(), s.load.triangle_force.end(), Vec3::Zero());
  }
  const std::size_t nc = C.size();
  for (std::size_t k = 0; k < nc; ++k) {
    if (!C.active[k]) continue;
    Surface& s = surfaces[C.surface[k]];
    s.load.force -= C.force[k];
    s.load.torque -= (C.point[k] - s.motion.pivot).cross(C.force[k]);
    ++s.load.contacts;
    if (s.is_mesh) s.load.triangle_force[C.element[k]] -= C.force[k];
  }
}

}  // namespace draftlab::dem

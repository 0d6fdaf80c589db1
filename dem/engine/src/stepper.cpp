// The time loop. A run of steps is one OpenMP parallel region (left only to rebuild the
// neighbour lists, which has its own parallel loops), with two phases and two barriers per step:
//   contacts: each thread evaluates the contacts of its range of spheres (forces.cpp);
//   bodies:   each thread gathers the reactions into its range of bodies, ends the step with the
//             second half kick (velocity Verlet) and, unless it is the last, begins the next one
//             at once with the first half kick and the drift, updating its spheres.
// Fusing the end of one step with the start of the next changes no arithmetic: each body sees
// the same operations in the same order as with separate loops. Nothing is allocated per step.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "system_impl.hpp"

namespace draftlab::dem {
namespace {

// Angular momentum and angular velocity through the principal frame (R: principal -> world):
// L = R (I .* R^T w) and w = R (R^T L ./ I), a matrix-vector product each way instead of the
// world inertia tensor R I R^T built as a 3 x 3 product.
Vec3 momentum_of(const Mat3& R, const Vec3& I, const Vec3& w) {
  return R * I.cwiseProduct(R.transpose() * w);
}
Vec3 omega_of(const Mat3& R, const Vec3& I, const Vec3& L) {
  return R * (R.transpose() * L).cwiseQuotient(I);
}

Quat rotation_of(const Vec3& w, double h) {
  const double a = w.norm() * h;
  if (a == 0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(a, w.normalized()));
}

std::string unstable(long step, double time, const std::string& what) {
  std::ostringstream m;
  m << "simulation unstable at step " << step << " (t = " << time << " s): " << what
    << "; reduce the time step, or check stiffness, velocities and the initial overlaps";
  return m.str();
}

// [begin, end) of item range k of `parts` equal parts.
std::pair<long, long> part(long n, int k, int parts) { return {n * k / parts, n * (k + 1) / parts}; }

// A sphere's force and torque: its own sums from the force pass less the reactions of the pairs
// that cross into its block, in crossing reverse-list order (the order that keeps the result
// independent of the thread count).
[[gnu::always_inline]] inline void gather_sphere(const Spheres& S, const Pairs& P, std::uint32_t s, Vec3& f,
                                                 Vec3& t) {
  f = S.force[s];
  t = S.torque[s];
  for (std::uint32_t r = P.cross_rev_begin[s]; r < P.cross_rev_begin[s + 1]; ++r) {
    const Reaction& q = P.reaction[r];
    f -= q.force;
    t += q.torque;
  }
}

}  // namespace

// v += h/2 a for a clump (angular: L += h/2 T, omega from L through the current orientation R).
[[gnu::always_inline]] static inline void kick(Bodies& B, long b, const Mat3& R, const Vec3& f, const Vec3& t,
                                               double h, const Vec3& g) {
  B.v[b] += h * (f * B.inv_mass[b] + g);
  B.w[b] = omega_of(R, B.inertia[b], momentum_of(R, B.inertia[b], B.w[b]) + h * t);
}

DRAFTLAB_DEM_KERNEL void System::Impl::bodies_range(long b0, long b1, BodyPhase what, PhaseStats& st) {
  Bodies& B = bodies;
  Spheres& S = spheres;
  const Pairs& P = pairs;
  const double half = 0.5 * dt;
  const Vec3 g = settings.gravity;
  double speed2 = 0, disp2 = 0;
  bool bad = false;
  for (long b = b0; b < b1; ++b) {
    const std::uint32_t s0 = B.sphere_begin[b], s1 = s0 + B.sphere_count[b];
    if (B.kind[b] == kBodySphere) {
      // A single sphere, the bulk of a bed: body and sphere are one, the state stays in registers.
      Vec3 f, t;
      if (what.gather) {
        gather_sphere(S, P, s0, f, t);
        B.force[b] = f;
        B.torque[b] = t;
      } else {
        f = B.force[b];
        t = B.torque[b];
      }
      const bool free = !B.prescribed[b];
      const Vec3 dv = half * (f * B.inv_mass[b] + g);  // the same kick ends a step and begins the next
      const Vec3 dw = (half / B.inertia[b].x()) * t;
      Vec3 v = B.v[b], w = B.w[b];
      if (what.end_step) {
        if (free) v += dv, w += dw;
        speed2 = std::max(speed2, v.squaredNorm());
      }
      if (what.begin_step) {
        if (free) v += dv, w += dw;
        const Vec3 x = B.x[b] + dt * v;
        B.x[b] = x;
        S.x[s0] = x;
        S.v[s0] = v;
        S.w[s0] = w;
        const double d2 = (x - S.x_at_build[s0]).squaredNorm();
        if (!(d2 <= 1e300)) bad = true;  // also catches NaN
        disp2 = std::max(disp2, d2);
      }
      B.v[b] = v;
      B.w[b] = w;
      continue;
    }
    if (what.gather) {
      // Reactions in reverse-list order; a clump sums its spheres' forces and moments.
      Vec3 fb = Vec3::Zero(), tb = Vec3::Zero();
      for (std::uint32_t s = s0; s < s1; ++s) {
        Vec3 f, t;
        gather_sphere(S, P, s, f, t);
        fb += f;
        tb += t + S.lever[s].cross(f);
      }
      B.force[b] = fb;
      B.torque[b] = tb;
    }
    if (!what.end_step && !what.begin_step) continue;
    Mat3 R = B.q[b].toRotationMatrix();
    if (what.end_step) {
      if (!B.prescribed[b]) kick(B, b, R, B.force[b], B.torque[b], half, g);
      speed2 = std::max(speed2, B.v[b].squaredNorm());
    }
    if (!what.begin_step) continue;
    // Kick by h/2, then drift by h. A clump's orientation advances with the angular momentum
    // held fixed: a half rotation gives the midpoint orientation, whose omega turns the full step.
    if (!B.prescribed[b]) kick(B, b, R, B.force[b], B.torque[b], half, g);
    B.x[b] += dt * B.v[b];
    if (!B.w[b].isZero(0)) {
      const Vec3 L = momentum_of(R, B.inertia[b], B.w[b]);
      const Quat q_mid = (rotation_of(B.w[b], half) * B.q[b]).normalized();
      const Vec3 w_mid = omega_of(q_mid.toRotationMatrix(), B.inertia[b], L);
      B.q[b] = (rotation_of(w_mid, dt) * B.q[b]).normalized();
      R = B.q[b].toRotationMatrix();
      if (!B.prescribed[b]) B.w[b] = omega_of(R, B.inertia[b], L);
    }
    for (std::uint32_t s = s0; s < s1; ++s) {
      S.lever[s] = R * S.offset[s];
      S.x[s] = B.x[b] + S.lever[s];
      S.v[s] = B.v[b] + B.w[b].cross(S.lever[s]);
      S.w[s] = B.w[b];
      const double d2 = (S.x[s] - S.x_at_build[s]).squaredNorm();
      if (!(d2 <= 1e300)) bad = true;  // also catches NaN
      disp2 = std::max(disp2, d2);
    }
  }
  st.max_speed2 = std::max(st.max_speed2, speed2);
  st.max_displacement2 = std::max(st.max_displacement2, disp2);
  st.non_finite = st.non_finite || bad;
}

// The per-body phase is split by its own cost, not by the force pass's blocks: a sphere to move
// and each crossing reaction to gather (the reactions go to the later blocks, so by blocks the
// second of two threads gathered five times the first's and took 2.4x as long; 4,787 spheres,
// measured). A reaction gathered costs 2.9 spheres' integration when another thread wrote it
// and 0.8 when the same one did (same bed, fitted to the two threads' phase times); 2 is between.
std::pair<long, long> System::Impl::body_part(int tid, int team) const {
  const long nb = static_cast<long>(bodies.size());
  if (pairs.cross_rev_begin.size() != spheres.size() + 1) return part(nb, tid, team);
  constexpr double kReactionCost = 2.0;
  auto cost = [&](std::uint32_t sphere) { return sphere + kReactionCost * pairs.cross_rev_begin[sphere]; };
  const double total = cost(static_cast<std::uint32_t>(spheres.size()));
  auto body_at = [&](int k) {
    if (k >= team) return nb;
    const double target = total * k / team;
    const auto& first = bodies.sphere_begin;
    return static_cast<long>(
        std::partition_point(first.begin(), first.end(), [&](std::uint32_t s) { return cost(s) < target; }) -
        first.begin());
  };
  return {body_at(tid), body_at(tid + 1)};
}

bool System::Impl::needs_rebuild(double max2) const {
  if (lists_dirty) return true;
  const double d = std::sqrt(max2);
  double surface = 0;
  for (const auto& s : surfaces) surface = std::max(surface, s.moved_since_build);
  return 2 * d > skin || d + surface > skin;
}

// Runs steps until steps_left is 0 (done) or the lists need a rebuild (not done: the first half
// of the next step has been made, so the caller rebuilds and comes back with Entry::mid_step).
System::Impl::RegionEnd System::Impl::run_region(Entry entry, long& steps_left) {
  const long ns = static_cast<long>(spheres.size());
  const int nt = ns > settings.parallel_threshold ? threads() : 1;
  std::vector<PhaseStats> contact_stats(nt), body_stats(nt);
  const long nblocks = static_cast<long>(pairs.blocks());
  // Each thread's block scratch: the running sums of its current block's spheres.
  std::vector<std::vector<Vec3>> block_scratch(nt, std::vector<Vec3>(2 * std::size_t{pairs.largest_block}));
  RegionEnd end;
  long left = steps_left;
#pragma omp parallel num_threads(nt)
  {
    const int tid = omp_get_thread_num(), team = omp_get_num_threads();
    const auto [k0, k1] = part(nblocks, tid, team);  // blocks are of equal work
    Vec3* const acc = block_scratch[tid].data();
    const auto [b0, b1] = body_part(tid, team);
    Entry at = entry;
    long my_left = left;  // every thread counts the same steps
    for (;;) {
      BodyPhase what;
      if (at == Entry::begin_step) {
        what.begin_step = true;
      } else {
        contact_stats[tid] = {};
        contacts_range(k0, k1, acc, contact_stats[tid]);
#pragma omp barrier
        PhaseStats c;
        for (int k = 0; k < team; ++k) {
          c.max_overlap_ratio = std::max(c.max_overlap_ratio, contact_stats[k].max_overlap_ratio);
          c.max_tangential_rate = std::max(c.max_tangential_rate, contact_stats[k].max_tangential_rate);
          c.active_pairs += contact_stats[k].active_pairs;
          c.active_surface += contact_stats[k].active_surface;
        }
        if (!(c.max_overlap_ratio <= settings.overlap_limit)) {
#pragma omp master
          {
            max_overlap = c.max_overlap_ratio;
            std::ostringstream m;
            m << "an overlap reached " << c.max_overlap_ratio * 100 << " % of the smaller radius (limit "
              << settings.overlap_limit * 100 << " %)";
            end.error = unstable(steps, time, m.str());
          }
          break;
        }
        what.gather = true;
        what.end_step = at == Entry::mid_step;
        if (what.end_step) --my_left;
        what.begin_step = my_left > 0;
#pragma omp master
        {
          max_overlap = c.max_overlap_ratio;
          max_tangential_rate = c.max_tangential_rate;
          active_pairs = static_cast<std::size_t>(c.active_pairs);
          active_surface = static_cast<std::size_t>(c.active_surface);
          forces_valid = true;
          loads_stale = true;
          if (what.end_step) time += dt, ++steps;
        }
      }
      body_stats[tid] = {};
#pragma omp master
      if (what.begin_step) move_surfaces(dt);
      bodies_range(b0, b1, what, body_stats[tid]);
#pragma omp barrier
      PhaseStats b;
      for (int k = 0; k < team; ++k) {
        b.max_speed2 = std::max(b.max_speed2, body_stats[k].max_speed2);
        b.max_displacement2 = std::max(b.max_displacement2, body_stats[k].max_displacement2);
        b.non_finite = b.non_finite || body_stats[k].non_finite;
      }
      const double limit = settings.speed_limit_m_per_s;
      if (what.end_step && !(b.max_speed2 <= limit * limit)) {
#pragma omp master
        {
          std::ostringstream m;
          m << "a body reached " << std::sqrt(b.max_speed2) << " m/s (limit " << limit << " m/s)";
          end.error = unstable(steps, time, m.str());
        }
        break;
      }
      if (!what.begin_step) {
#pragma omp master
        end.done = true;
        break;
      }
      if (b.non_finite) {
#pragma omp master
        {
          std::ostringstream m;
          m << "step " << steps << " (t = " << time << " s): a sphere position is no longer a finite number";
          end.error = m.str();
        }
        break;
      }
      if (needs_rebuild(b.max_displacement2)) break;  // the first half of the next step is made
      at = Entry::mid_step;
    }
#pragma omp master
    left = my_left;
  }
  steps_left = left;
  return end;
}

void System::Impl::run_steps(long n) {
  if (n <= 0) return;
  Entry entry = Entry::begin_step;
  if (!forces_valid) {
    update_spheres();
    if (needs_rebuild()) rebuild();
    entry = Entry::fresh;
  }
  long left = n;
  for (;;) {
    const RegionEnd end = run_region(entry, left);
    if (!end.error.empty()) throw InstabilityError(end.error);
    if (end.done) return;
    rebuild();
    entry = Entry::mid_step;
  }
}

}  // namespace draftlab::dem

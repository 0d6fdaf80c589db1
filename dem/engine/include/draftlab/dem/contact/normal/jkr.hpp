#pragma once
// Normal law: JKR, which replaces Hertz (it is not a cohesion force added to it), as EDEM's
// "Hertz-Mindlin with JKR" describes it, with the surface energy gamma normalised so that the
// pull-off force is EDEM's stated F_pullout = -3/2 pi gamma R*:
//   F(a)     = 4 E* a^3 / (3 R*) - sqrt(8 pi gamma E*) a^3/2         (positive = repulsive)
//   delta(a) = a^2 / R* - sqrt(2 pi gamma a / E*)
// (EDEM's page prints the attraction as 4 sqrt(pi gamma E*) a^3/2 and delta with 4 pi gamma; that
// curve's minimum is -3 pi gamma R*, twice its own stated pull-off, so we keep the stated pull-off:
// the printed form corresponds to gamma = work of adhesion / 2.)
// The contact forms at delta = 0 and is kept while the gap is smaller than the critical separation,
// the end of the stable branch d delta/d a = 0: a_c^3 = pi gamma R*^2 / (8 E*), where the force is
// -5/9 of the pull-off (displacement-controlled JKR separation).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace draftlab::dem::contact {

inline double jkr_attraction_coefficient(double E_eff, double gamma) {
  return std::sqrt(8.0 * std::numbers::pi * gamma * E_eff);
}

inline double jkr_force(double E_eff, double r_eff, double gamma, double a) {
  return (4.0 / 3.0) * E_eff * a * a * a / r_eff -
         jkr_attraction_coefficient(E_eff, gamma) * a * std::sqrt(a);
}

inline double jkr_overlap(double E_eff, double r_eff, double gamma, double a) {
  return a * a / r_eff - std::sqrt(2.0 * std::numbers::pi * gamma * a / E_eff);
}

inline double jkr_critical_contact_radius(double E_eff, double r_eff, double gamma) {
  return std::cbrt(std::numbers::pi * gamma * r_eff * r_eff / (8.0 * E_eff));
}

// c = sqrt(2 pi gamma / E*) of the overlap relation delta = x^4 / R* - c x (x = sqrt(a)), a pair
// constant (PairCoefficients::jkr_c).
inline double jkr_overlap_coefficient(double E_eff, double gamma) {
  return std::sqrt(2.0 * std::numbers::pi * gamma / E_eff);
}

// The relation without units. With s^3 = c R* (s: the scale of x), x = s u and D = c s, it reads
// u^4 - u = t = delta / D for every pair; the stable branch is u >= u_c = 4^(-1/3), where
// t >= t_c = -3/4 u_c (delta_c = D t_c), and there a = s^2 u^2 and
//   F = 2 pi gamma R* u^3 (4/3 u^3 - 2),  its Hertz part 8/3 pi gamma R* u^6
// (E* c^2 = 2 pi gamma), so the force needs neither E* nor a root once u is known.
namespace jkr_detail {

inline constexpr double kCriticalU = 0.629960524947436582383605303639;   // 4^(-1/3)
inline constexpr double kCriticalT = -0.472470393710577436787703977729;  // -3/4 4^(-1/3)

// v^(-1/3) of a positive normal double, inline (libm's cbrt is a call, with frexp and scalbn behind
// it, that took a fifth of a cohesive heap's CPU; the reciprocal spares the law a division). The
// start subtracts a third of v's bits from 4/3 of the exponent bias, lowered by 0.066 of a binade so
// that its error (within 3.4 %) is balanced. With q = v y^3, the [2/2] Pade approximant of q^(-1/3)
// at q = 1 (error O((q-1)^5)) takes it to 2e-8, and the series (1 - e)^(-1/3) = 1 + e/3 + 2e^2/9 +
// O(e^3), e = 1 - q, to 2e-16 without a second division (jkr_solve_test).
inline double inverse_cube_root(double v) {
  double y = std::bit_cast<double>(0x553EF10000000000ull - std::bit_cast<std::uint64_t>(v) / 3);
  const double q = v * y * y * y;
  y *= (q * (5 * q + 35) + 14) / (q * (14 * q + 35) + 5);
  const double e = 1 - v * y * y * y;
  return y + y * e * (1.0 / 3.0 + e * (2.0 / 9.0));
}

}  // namespace jkr_detail

// Most negative overlap (largest gap) at which a JKR contact still holds: delta(a_c), which is
// D t_c (the relation without units, above).
inline double jkr_critical_overlap(double E_eff, double r_eff, double gamma) {
  const double c = jkr_overlap_coefficient(E_eff, gamma);
  const double v = c * r_eff;
  const double r = jkr_detail::inverse_cube_root(v);
  return jkr_detail::kCriticalT * c * (v * r * r);
}

// Zero-force (equilibrium) contact radius a0^3 = 9 pi gamma R*^2 / (2 E*).
inline double jkr_equilibrium_contact_radius(double E_eff, double r_eff, double gamma) {
  return std::cbrt(9.0 * std::numbers::pi * gamma * r_eff * r_eff / (2.0 * E_eff));
}

// The law's reach: the largest gap (negative overlap) a formed contact holds at, -delta_c. It grows
// with R*, so the neighbour lists take it at the largest sphere.
inline double jkr_reach(double E_eff, double r_eff, double gamma) {
  return -jkr_critical_overlap(E_eff, r_eff, gamma);
}

inline double jkr_pull_off_force(double r_eff, double gamma) {
  return 1.5 * std::numbers::pi * gamma * r_eff;
}

namespace jkr_detail {

// The root of u^4 - u = t on the stable branch, by bisection then Newton, usable at compile time.
constexpr double solve_reference(double t) {
  double lo = kCriticalU, hi = 2.0;
  while (hi * hi * hi * hi - hi < t) hi *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (mid * mid * mid * mid - mid < t ? lo : hi) = mid;
  }
  double u = hi;
  for (int i = 0; i < 3; ++i) {
    const double d = 4 * u * u * u - 1;
    if (d <= 0) break;
    u -= (u * u * u * u - u - t) / d;
  }
  return u;
}

// u against tau = t - t_c, tabulated with each binade of tau split in kPerBinade pieces, from
// 2^kLowBinade to 2^kHighBinade (t = 63.5). The piece is read off tau's exponent and leading
// mantissa bits, with no root or division, and the pieces shrink towards the critical point as the
// square-root turn of u(tau) there needs. A cubic Hermite piece (values and du/dtau = 1 / (4 u^3 - 1)
// at both ends), stored as a cubic in tau itself, starts within 5e-7 of the root (jkr_solve_test)
// and one Halley step takes that to rounding.
inline constexpr int kPerBinade = 8;  // a power of 2: the index takes kMantissaBits = log2 of it
inline constexpr int kMantissaBits = 3;
inline constexpr int kLowBinade = -20, kHighBinade = 6;
inline constexpr int kPieces = (kHighBinade - kLowBinade) * kPerBinade;
static_assert(1 << kMantissaBits == kPerBinade);

constexpr double power_of_two(int m) {
  double x = 1;
  for (int i = 0; i < (m > 0 ? m : -m); ++i) x = m > 0 ? 2 * x : x / 2;
  return x;
}

// Coefficients of c0 + tau (c1 + tau (c2 + tau c3)) for each piece.
constexpr std::array<std::array<double, 4>, kPieces> make_table() {
  std::array<std::array<double, 4>, kPieces> tab{};
  for (int k = 0; k < kPieces; ++k) {
    const double binade = power_of_two(kLowBinade + k / kPerBinade);
    const double t0 = binade * (1 + double(k % kPerBinade) / kPerBinade);
    const double h = binade / kPerBinade;
    const double u0 = solve_reference(t0 + kCriticalT), u1 = solve_reference(t0 + h + kCriticalT);
    const double d0 = h / (4 * u0 * u0 * u0 - 1),
                 d1 = h / (4 * u1 * u1 * u1 - 1);  // du/dr, r = (tau - t0) / h
    // The Hermite cubic in r, then in tau = t0 + h r.
    const double c1 = d0 / h, c2 = (3 * (u1 - u0) - 2 * d0 - d1) / (h * h),
                 c3 = (2 * (u0 - u1) + d0 + d1) / (h * h * h);
    tab[k] = {u0 - c1 * t0 + c2 * t0 * t0 - c3 * t0 * t0 * t0, c1 - 2 * c2 * t0 + 3 * c3 * t0 * t0,
              c2 - 3 * c3 * t0, c3};
  }
  return tab;
}

inline constexpr auto kTable = make_table();

// Start for u^4 - u = t, t >= t_c.
inline double initial_u(double t) {
  const double tau = std::max(t - kCriticalT, 0.0);
  const long k = static_cast<long>(std::bit_cast<std::uint64_t>(tau) >> (52 - kMantissaBits)) -
                 static_cast<long>(1023 + kLowBinade) * kPerBinade;
  if (k >= 0 && k < kPieces) {
    const auto& p = kTable[static_cast<std::size_t>(k)];
    return p[0] + tau * (p[1] + tau * (p[2] + tau * p[3]));
  }
  if (k < 0) {
    // Within 1e-3 of the critical point in w = sqrt(tau): tau = 6 u_c^2 e^2 + 4 u_c e^3 + e^4
    // (e = u - u_c) gives u = u_c + w / (sqrt(6) u_c) - 2/9 w^2 + O(w^3).
    const double w = std::sqrt(tau);
    return kCriticalU + w * (0.648053765746555210095152254874 - w * (2.0 / 9.0));
  }
  // u = q y, q = t^(1/4), e = q^-3: y^4 = 1 + e y gives y = 1 + e/4 - e^2/32 + 7 e^4/2048 + O(e^5).
  const double q = std::sqrt(std::sqrt(t));
  const double iq = 1.0 / q;
  const double e = iq * iq * iq;
  return q * (1.0 + e * (0.25 + e * (-1.0 / 32.0 + e * e * (7.0 / 2048.0))));
}

// One Halley step on g(u) = u^4 - u - t (cubic convergence): at the starts above its error is at
// rounding. At the critical point itself g and g' may both round to 0; the start is then the root.
inline double halley_u(double u, double t) {
  const double u2 = u * u;
  const double g = u2 * u2 - u - t;
  const double g1 = 4 * u2 * u - 1;
  const double g2 = 12 * u2;
  const double den = 2 * g1 * g1 - g * g2;
  return den != 0 ? u - 2 * g * g1 / den : u;
}

}  // namespace jkr_detail

struct JkrState {
  bool holds = false;      // false: the gap is past the critical separation (t < t_c)
  double a = 0;            // contact radius
  double force = 0;        // F(a), positive = repulsive
  double hertz_force = 0;  // its repulsive part 4/3 E* a^3 / R* (what EDEM's friction sees)
};

// The contact at overlap delta, c = jkr_overlap_coefficient(E*, gamma): an inverse cube root (one
// division) and one division for the Halley step; square roots only within 1e-6 of t_c and beyond
// t = 63.5.
inline JkrState jkr_state(double c, double r_eff, double gamma, double delta) {
  JkrState out;
  const double v = c * r_eff;
  const double inv_s = jkr_detail::inverse_cube_root(v);
  const double t = delta * (inv_s / c);  // delta / D
  if (t < jkr_detail::kCriticalT) return out;
  const double u = jkr_detail::halley_u(jkr_detail::initial_u(t), t);
  const double u3 = u * u * u;
  const double x = v * inv_s * inv_s * u;  // s u = sqrt(a)
  const double scale = 2.0 * std::numbers::pi * gamma * r_eff;
  out.holds = true;
  out.a = x * x;
  out.hertz_force = scale * (4.0 / 3.0) * u3 * u3;
  out.force = out.hertz_force - 2.0 * scale * u3;
  return out;
}

// Contact radius on the stable branch for an overlap delta >= critical overlap.
inline double jkr_contact_radius(double E_eff, double r_eff, double gamma, double delta) {
  const double c = jkr_overlap_coefficient(E_eff, gamma);
  const double v = c * r_eff;
  const double inv_s = jkr_detail::inverse_cube_root(v);
  const double t = std::max(delta * (inv_s / c), jkr_detail::kCriticalT);
  const double x = v * inv_s * inv_s * jkr_detail::halley_u(jkr_detail::initial_u(t), t);
  return x * x;
}

}  // namespace draftlab::dem::contact

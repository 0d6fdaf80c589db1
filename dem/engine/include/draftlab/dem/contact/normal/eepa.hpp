#pragma once
// Normal law: the Edinburgh Elasto-Plastic Adhesion model (EEPA; Thakur, Morrissey, Sun, Chen &
// Ooi 2014, Granular Matter 16:383-400; Morrissey 2013, PhD thesis, Edinburgh), in the form that
// LIGGGHTS's `normal_model_edinburgh.h` and Itasca PFC's `eepa` model implement, with the
// adhesive stiffness k_adh a parameter (LIGGGHTS's fixKc form, not re-derived from a surface
// energy). Positive = repulsive; delta the overlap, delta_p the plastic overlap (history):
//   loading       f = k1 delta^n                        while k2 (delta^n - delta_p^n) >= k1 delta^n
//   un/reloading  f = k2 (delta^n - delta_p^n)          while that lies above the adhesive branch
//   adhesive      f = -k_adh delta^chi                  otherwise
// and a constant attraction f0 on top of all three: F = f - f0. k2 = k1 / (1 - lambda_p) (lambda_p
// the plasticity ratio). On the loading curve delta_p^n = lambda_p delta^n, so the unloading line
// starts where loading stopped; on the adhesive branch delta_p^n = delta^n + (k_adh/k2) delta^chi,
// so reloading leaves from the current point (Thakur et al. 2014, Fig. 2; LIGGGHTS's `newDeltaMax`).
// The most attractive force on unloading, where the k2 line meets the adhesive branch, thus grows
// with the plastic overlap; for n = chi:
//   delta_min^n = k2 delta_p^n / (k2 + k_adh),  F_min = -k_adh k2 delta_p^n / (k2 + k_adh) - f0.
// The contact lives while the surfaces overlap (Itasca: active while the gap is <= 0; LIGGGHTS
// evaluates it only for intersecting surfaces), so its reach is 0 and the plastic overlap is
// forgotten when the surfaces part. n and chi are 1 (linear) or 3/2 (Hertz-like), so that no
// general power is taken in the force loop.
#include <cmath>

namespace draftlab::dem::contact {

// x^e for e = 1 or 3/2.
inline double eepa_power(double x, bool linear) { return linear ? x : x * std::sqrt(x); }
// The inverse: y^(1/e).
inline double eepa_root(double y, bool linear) { return linear ? y : std::cbrt(y * y); }

struct EepaForce {
  double force;      // f - f0, positive = repulsive
  double delta_p_n;  // the plastic overlap to the power n after this step
};

// delta > 0; delta_p_n the stored plastic overlap to the power n; lambda_p = 1 - k1/k2.
inline EepaForce eepa_force(double k1, double k2, double lambda_p, double k_adh, double f0, bool n_linear,
                            bool chi_linear, double delta, double delta_p_n) {
  const double dn = eepa_power(delta, n_linear);
  if (lambda_p * dn >= delta_p_n) return {k1 * dn - f0, lambda_p * dn};  // on the loading curve
  const double f_line = k2 * (dn - delta_p_n);
  const double f_adh = -k_adh * eepa_power(delta, chi_linear);
  if (f_line > f_adh) return {f_line - f0, delta_p_n};
  return {f_adh - f0, dn - f_adh / k2};
}

// k1 from the pair's modulus when the user gives none, as LIGGGHTS's edinburgh model does:
// 4/3 E* sqrt(R*) for n = 3/2 (Hertz's own constant), 2 E* R* for n = 1.
inline double eepa_loading_stiffness_from_modulus(double E_eff, double r_eff, bool n_linear) {
  return n_linear ? 2.0 * E_eff * r_eff : (4.0 / 3.0) * E_eff * std::sqrt(r_eff);
}

// The slope of the loading curve, n k1 delta^(n-1): the stiffness the dashpot takes (for k1 from
// the modulus and n = 3/2 it is Hertz's S_n = 2 E* sqrt(R* delta), so the damping is Hertz-Mindlin's).
inline double eepa_loading_slope(double k1, double delta, bool n_linear) {
  return n_linear ? k1 : 1.5 * k1 * std::sqrt(delta);
}

}  // namespace draftlab::dem::contact

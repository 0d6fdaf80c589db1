#pragma once
// Materials and per-pair interaction properties, and the coefficients the force loop reads.
#include <string>

namespace draftlab::dem {

struct Material {
  std::string name;
  double shear_modulus_Pa = 0;
  double poisson_ratio = 0;
  double density_kg_per_m3 = 0;
  double youngs_modulus_Pa() const { return 2.0 * shear_modulus_Pa * (1.0 + poisson_ratio); }
};

// The normal law of a pair (contact/normal/).
enum class NormalLaw {
  hertz,  // Hertz (EDEM's and LIGGGHTS's Hertz-Mindlin)
  jkr,    // EDEM's Hertz-Mindlin with JKR: surface energy, pull-off 1.5 pi gamma R*
  eepa,   // Edinburgh Elasto-Plastic Adhesion (Thakur et al. 2014): plastic loading, adhesion growing with it
};

// An attraction added to the normal law (contact/cohesion/). The values are a checkpoint's bytes:
// 1, once JKR, is read as NormalLaw::jkr (checkpoint.cpp) and never reused.
enum class Cohesion {
  none = 0,
  sjkr = 2,  // LIGGGHTS's simplified JKR: F = k A (cohesion energy density times contact area)
};

enum class Rolling {
  none,
  constant_torque,  // EDEM's standard model: tau_i = -mu_r Fn R_i omega_i/|omega_i|
  epsd2,            // LIGGGHTS's elastic-plastic spring (Iwashita & Oda): k_r = k_t R*^2
};

// The EEPA law's parameters (contact/normal/eepa.hpp). Stiffnesses in N/m^n and N/m^chi.
struct EepaParameters {
  // k1; 0 takes it from the pair's modulus, 4/3 E* sqrt(R*) (n = 3/2) or 2 E* R* (n = 1), as
  // LIGGGHTS's edinburgh model does, so that it scales with the particles by itself.
  double loading_stiffness = 0;
  double plasticity_ratio = 0.5;          // lambda_p = 1 - k1/k2, in [0, 1); 0 is elastic
  double adhesive_stiffness = 0;          // k_adh of the adhesive branch -k_adh delta^chi
  double constant_pull_off_N = 0;         // f0, an attraction >= 0 while the surfaces overlap
  double exponent = 1.5;                  // n of the loading and unloading curves: 1 or 1.5
  double adhesion_exponent = 1.5;         // chi of the adhesive branch: 1 or 1.5
};

// What the user states for one pair of materials (EDEM's "interaction" table).
struct Interaction {
  double restitution = 0.5;       // 0 < e <= 1
  double static_friction = 0.5;   // mu_s
  double rolling_friction = 0.0;  // mu_r
  Cohesion cohesion = Cohesion::none;
  double surface_energy_J_per_m2 = 0.0;            // JKR gamma
  double cohesion_energy_density_J_per_m3 = 0.0;   // SJKR k
  Rolling rolling = Rolling::constant_torque;
  // JKR only: the dashpots' stiffness from the overlap, S_n = 2 E* sqrt(R* max(delta, 0)), as in
  // Hertz-Mindlin (EDEM's page: "both dissipation terms are as in Hertz-Mindlin"), instead of
  // from the JKR contact radius a (the default), which at JKR's zero-force contact is sqrt(3)
  // times sqrt(R* delta) (there delta = a^2 / (3 R*)) and so damps 3^(1/4) = 1.32 times as hard.
  // EDEM's code is not public.
  bool jkr_dashpot_from_overlap = false;
  NormalLaw normal = NormalLaw::hertz;
  EepaParameters eepa;
};

// A wall or tool face that only pushes: no friction, no adhesion, no rolling resistance (a
// smooth, frictionless bin wall). restitution: of the wall contact (its dashpot).
Interaction frictionless_wall(double restitution = 0.5);

// Pair constants derived once from two materials and their interaction.
struct PairCoefficients {
  double E_eff = 0;        // 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
  double G_eff = 0;        // 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j
  double damping = 0;      // 2 sqrt(5/6) |beta|, beta = ln e / sqrt(ln^2 e + pi^2)
  double tangential_ratio = 0;  // sqrt(St / Sn) = sqrt(4 G* / E*)
  double mu_s = 0;
  double mu_r = 0;
  NormalLaw normal = NormalLaw::hertz;
  Cohesion cohesion = Cohesion::none;
  double gamma = 0;        // surface energy (JKR)
  double jkr_c = 0;        // JKR: sqrt(2 pi gamma / E*) (contact::jkr_overlap_coefficient)
  double k_cohesion = 0;   // cohesion energy density (SJKR)
  Rolling rolling = Rolling::none;
  bool jkr_dashpot_from_overlap = false;
  // EEPA (contact/normal/eepa.hpp).
  double eepa_k1 = 0;                // 0: from E* and R* at each contact
  double eepa_k2_over_k1 = 1;        // 1 / (1 - lambda_p)
  double eepa_lambda_p = 0;
  double eepa_k_adh = 0;
  double eepa_f0 = 0;
  bool eepa_n_linear = false;        // n = 1 (else 3/2)
  bool eepa_chi_linear = false;      // chi = 1 (else 3/2)
};

// Throws InputError (field named) on a property out of range.
PairCoefficients pair_coefficients(const Material& a, const Material& b, const Interaction& in);

// EDEM's and LIGGGHTS's damping ratio from restitution (0 for e = 1).
double restitution_beta(double restitution);

// Rayleigh time step of a sphere: pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time_step(double radius_m, const Material& m);

}  // namespace draftlab::dem

#pragma once
// Particle-size scaling of a pair's contact parameters: an interaction calibrated on particles of
// diameter d0, applied to particles of diameter d = s d0, keeps the bulk behaviour when every
// contact force at the same strain (overlap / d) grows as s^2, so that stresses (force / d^2) stay
// the same. Thakur, Ooi & Ahmadian 2016 (Powder Technol. 293:130-137, bilinear elasto-plastic
// adhesive law): contact stiffness ~ d, adhesive force ~ d^2; Feng & Owen 2014 (Comp. Part. Mech.
// 1:159-168): with moduli, densities and dimensionless coefficients kept, Hertz-type laws are
// scale-invariant by themselves. Hence, for a law F = k delta^n, k ~ d^(2-n):
//   Hertz, Mindlin, damping (E*, G*, restitution)          unchanged (their k ~ E* sqrt(R*))
//   friction mu_s, rolling friction mu_r                     unchanged (dimensionless)
//   JKR surface energy gamma (pull-off 3/2 pi gamma R*)      ~ d
//   SJKR cohesion energy density k (F = k A, A ~ d^2)        unchanged
//   EEPA k1 (given) ~ d^(2-n), k_adh ~ d^(2-chi), f0 ~ d^2;  lambda_p unchanged; k1 from E* unchanged
// The granular Bond number (adhesion / weight ~ 1/d) is then not kept: coarse particles of the
// same calibration are relatively less cohesive, as the bulk stresses, not the particles, demand.
#include "draftlab/dem/material.hpp"

namespace draftlab::dem {

// Throws InputError (field "particle_diameter_m") unless both diameters are > 0 and finite.
Interaction scale_interaction(const Interaction& calibrated, double calibrated_diameter_m, double diameter_m);

}  // namespace draftlab::dem

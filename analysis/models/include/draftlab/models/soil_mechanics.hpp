#pragma once
// The limit-equilibrium soil wedge in front of a tool, shared by the McKyes-Ali and the
// Godwin-O'Dogherty models. Conventions (McKyes 1985, Soil Cutting and Tillage, ch. 4):
// alpha = rake angle of the tool face from the horizontal, beta = failure-plane angle from the
// horizontal, phi = soil internal friction angle, delta = soil-tool friction angle. The force P
// of the tool on the soil is inclined at delta to the face normal, so the draft is
// H = P sin(alpha + delta) and the part pulling the tool down into the soil is P cos(alpha + delta).
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/core/treatment.hpp"

namespace draftlab::models {

// A treatment in SI, the inputs of the wedge equations.
struct ToolCase {
  double depth_m = 0.0;  // the working (attained when known) depth
  double width_m = 0.0;
  double rake_rad = 0.0;
  double speed_m_per_s = 0.0;
};

// Soil parameters in SI. gamma = rho g.
struct SoilSI {
  double density_kg_per_m3 = 0.0;
  double unit_weight_N_per_m3 = 0.0;
  double cohesion_Pa = 0.0;
  double phi_rad = 0.0;
  double delta_rad = 0.0;
  double adhesion_Pa = 0.0;
  double surcharge_Pa = 0.0;
};

ToolCase tool_case(const Treatment& treatment);
struct SoilProblem {
  std::string field;
  std::string why;
};
// The first parameter outside what the models represent, if any.
std::optional<SoilProblem> find_soil_problem(const Soil& soil);
// Throws InputError naming that parameter.
void validate_soil(const Soil& soil, const std::string& file = "");
SoilSI soil_si(const Soil& soil);

// Dimensionless factors of P = w (gamma d^2 N_gamma + c d N_c + q d N_q + c_a d N_a).
struct WedgeFactors {
  double beta_rad = 0.0;
  double rupture_distance_m = 0.0;  // r = d (cot alpha + cot beta), surface length of the wedge
  double crescent_angle_rad = 0.0;  // rho, angle of each side crescent (0 for the 2D wedge)
  double denominator = 0.0;         // cos(alpha + delta) + sin(alpha + delta) cot(beta + phi)
  double n_gamma = 0.0;
  double n_c = 0.0;
  double n_q = 0.0;
  double n_a = 0.0;
};

// 2D wedge (per unit width): the w -> infinity limit of McKyes and Ali.
WedgeFactors wedge_factors_2d(double alpha, double delta, double phi, double beta);
// McKyes and Ali (1977) narrow blade: centre wedge of width w plus two side crescents.
WedgeFactors mckyes_ali_factors(double alpha, double delta, double phi, double beta, double depth_m,
                                double width_m);

// Failure angles for which the wedge can be in equilibrium: 0 < beta < pi/2 and
// alpha + delta + beta + phi < pi (else the denominator is not positive).
std::pair<double, double> admissible_beta(double alpha, double delta, double phi);

// Force of the tool on the soil for given factors, N.
inline double wedge_force_N(const WedgeFactors& f, const ToolCase& tool, const SoilSI& soil) {
  const double d = tool.depth_m;
  return tool.width_m * (soil.unit_weight_N_per_m3 * d * d * f.n_gamma + soil.cohesion_Pa * d * f.n_c +
                         soil.surcharge_Pa * d * f.n_q + soil.adhesion_Pa * d * f.n_a);
}

// Minimum of a function of one variable on (lo, hi) that is large at both ends: a coarse
// grid brackets the minimum, golden-section search refines it. Returns the argument.
template <class F>
double minimise_on(F&& f, double lo, double hi) {
  constexpr int kGrid = 48;
  const double step = (hi - lo) / kGrid;
  int best = 1;
  double best_value = f(lo + step);
  for (int i = 2; i < kGrid; ++i) {
    const double v = f(lo + i * step);
    if (v < best_value) {
      best_value = v;
      best = i;
    }
  }
  double a = lo + (best - 1) * step;
  double b = lo + (best + 1) * step;
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = b - kInvPhi * (b - a);
  double x2 = a + kInvPhi * (b - a);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int it = 0; it < 48; ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kInvPhi * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kInvPhi * (b - a);
      f2 = f(x2);
    }
  }
  return 0.5 * (a + b);
}

}  // namespace draftlab::models

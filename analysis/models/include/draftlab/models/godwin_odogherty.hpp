#pragma once
// Godwin and O'Dogherty (2007) integrated model of a narrow tine, as on their ISTVS 2003 slides
// [P: dem-anchors.md 1.3]:
//   H = [ (gamma d^2 N_gamma + c d N_c + c_a d N_a + q d N_q) {w + d [m - (m-1)/3]}
//         + rho v^2 N_i d (w + 0.6 d) ] sin(alpha + delta)
// with the 2D wedge factors, m = r/d the forward rupture-distance ratio (Godwin and Spoor 1977),
// and the inertia factor after McKyes (1985)
//   N_i = [tan beta + cot(beta + phi)] / {[cos(alpha + delta) + sin(alpha + delta) cot(beta + phi)] (1 + tan
//   beta cot alpha)}.
// Above the critical depth d_c the soil fails forwards, sideways and upwards (the crescent); below
// it the soil flows round the tine in horizontal planes (lateral failure, Godwin and Spoor 1977).
// The lateral force per unit depth is taken as w [K_q (gamma z + q) + K_c c] with Brinch Hansen's
// (1961) deep factors, and d_c is the depth where that becomes smaller than the growth of the
// crescent force with depth, i.e. where the soil starts to fail in the cheaper mode [M: Godwin and
// Spoor used Meyerhof's deep-footing factors, which were not found in the stored sources].
#include <string>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/models/soil_mechanics.hpp"

namespace draftlab::models {

// Brinch Hansen (1961) ultimate lateral resistance at great depth of a vertical element in soil:
// K_c = N_c (1.58 + 4.09 tan^4 phi), K_q = K_c K_0 tan phi with K_0 = 1 - sin phi and
// N_c = (N_q - 1) cot phi, N_q = e^(pi tan phi) tan^2(45 deg + phi/2); K_c -> 8.14 as phi -> 0.
struct LateralFactors {
  double k_q = 0.0;
  double k_c = 0.0;
};
LateralFactors brinch_hansen_deep_factors(double phi);

struct GodwinResult {
  WedgeFactors factors;            // 2D factors at McKyes' failure angle
  double rupture_ratio = 0.0;      // m = r / d = cot alpha + cot beta
  double effective_width_m = 0.0;  // w + d_cr [m - (m-1)/3], d_cr = min(d, d_c)
  double inertia_factor = 0.0;     // N_i
  LateralFactors lateral;
  double critical_depth_m = 0.0;  // d_c
  double crescent_draft_N = 0.0;  // static crescent part, to min(d, d_c)
  double inertia_draft_N = 0.0;   // v^2 part, over the crescent
  double lateral_draft_N = 0.0;   // from d_c to d
  double draft_N = 0.0;
};

// critical_depth_m_override < 0: computed as above.
GodwinResult godwin_odogherty(const ToolCase& tool, const SoilSI& soil,
                              double critical_depth_m_override = -1.0);

// Soil extra "critical_depth_cm" fixes d_c (e.g. the thesis's observed 34 cm, 5.5/6).
DraftPrediction godwin_odogherty_prediction(const Treatment& treatment, const Soil& soil);

class GodwinOdoghertyModel : public DraftModel {
 public:
  std::string name() const override { return "godwin"; }
  DraftPrediction predict(const Treatment& treatment, const Soil& soil) const override {
    return godwin_odogherty_prediction(treatment, soil);
  }
};

}  // namespace draftlab::models

#pragma once
// McKyes and Ali (1977) three-dimensional model of a narrow blade (McKyes 1985, ch. 4):
//   P = w (gamma d^2 N_gamma + c d N_c + q d N_q + c_a d N_a),  draft H = P sin(alpha + delta).
// The failure angle beta is where the soil fails first. McKyes finds it by minimising the weight
// factor N_gamma and evaluates the other factors at that beta; Perumpral et al. (1983) minimise
// the total force instead (Onwualu and Watts 1998 compare both) [V: dem-anchors.md 1.2].
#include <string>

#include "draftlab/core/draft_model.hpp"
#include "draftlab/models/soil_mechanics.hpp"

namespace draftlab::models {

enum class FailureSearch {
  kMinimiseWeightFactor,  // McKyes
  kMinimiseTotalForce,    // Perumpral et al.
};

struct McKyesAliResult {
  WedgeFactors factors;
  double force_N = 0.0;          // P, on the tool face
  double draft_N = 0.0;          // H
  double vertical_down_N = 0.0;  // P cos(alpha + delta): > 0 pulls the tool into the soil
};

McKyesAliResult mckyes_ali(const ToolCase& tool, const SoilSI& soil, FailureSearch search);

// The model as a pure function of (Treatment, Soil), with the factors as details.
DraftPrediction mckyes_ali_prediction(const Treatment& treatment, const Soil& soil, FailureSearch search);

class McKyesAliModel : public DraftModel {
 public:
  explicit McKyesAliModel(FailureSearch search = FailureSearch::kMinimiseWeightFactor) : search_(search) {}
  std::string name() const override;
  DraftPrediction predict(const Treatment& treatment, const Soil& soil) const override {
    return mckyes_ali_prediction(treatment, soil, search_);
  }

 private:
  FailureSearch search_;
};

}  // namespace draftlab::models

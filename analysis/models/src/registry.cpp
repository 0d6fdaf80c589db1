#include "draftlab/models/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "draftlab/core/error.hpp"
#include "draftlab/models/asabe_d497.hpp"
#include "draftlab/models/godwin_odogherty.hpp"
#include "draftlab/models/mckyes_ali.hpp"

namespace draftlab::models {

bool ModelInputs::reads_soil(const std::string& field) const {
  return std::find(soil.begin(), soil.end(), field) != soil.end();
}

ModelInputs limit_equilibrium_inputs() {
  ModelInputs in;
  in.soil = {"bulk_density", "cohesion", "friction_angle", "soil_metal_friction_angle", "adhesion", "surcharge"};
  return in;
}

ModelInputs asabe_inputs() {
  ModelInputs in;
  in.soil = {"texture_class"};
  return in;
}

void ModelRegistry::add(const std::string& name, const std::string& summary, Factory factory, ModelInputs inputs) {
  for (auto& e : entries_)
    if (e.name == name) {
      e = {name, summary, std::move(factory), "", std::move(inputs)};
      return;
    }
  entries_.push_back({name, summary, std::move(factory), "", std::move(inputs)});
}

void ModelRegistry::add_unavailable(const std::string& name, const std::string& summary,
                                    const std::string& reason) {
  for (auto& e : entries_)
    if (e.name == name) {
      e = {name, summary, nullptr, reason, {}};
      return;
    }
  entries_.push_back({name, summary, nullptr, reason, {}});
}

const ModelRegistry::Entry& ModelRegistry::entry(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return e;
  throw InputError({"", std::nullopt, "--model"}, "unknown model '" + name + "'; known: " + names());
}

std::string ModelRegistry::names() const {
  std::string out;
  for (const auto& e : entries_) out += (out.empty() ? "" : "|") + e.name;
  return out;
}

std::unique_ptr<DraftModel> ModelRegistry::make(const std::string& name) const {
  const Entry& e = entry(name);
  if (!e.factory) throw std::runtime_error(e.unavailable);
  return e.factory();
}

ModelRegistry analytical_models() {
  ModelRegistry r;
  r.add("mckyes", "McKyes-Ali 3D wedge + side crescents, failure angle minimising N_gamma (McKyes 1985)",
        [] { return std::make_unique<McKyesAliModel>(FailureSearch::kMinimiseWeightFactor); },
        limit_equilibrium_inputs());
  r.add("mckyes-perumpral",
        "McKyes-Ali factors, failure angle minimising the total force (Perumpral et al. 1983)",
        [] { return std::make_unique<McKyesAliModel>(FailureSearch::kMinimiseTotalForce); },
        limit_equilibrium_inputs());
  r.add("godwin", "Godwin-O'Dogherty 2007: crescent above the critical depth, lateral below, v^2 inertia",
        [] { return std::make_unique<GodwinOdoghertyModel>(); }, limit_equilibrium_inputs());
  // The table is parsed when the model is made, not per prediction.
  r.add("asabe", "ASABE D497 subsoiler, narrow point (the thesis's ripper tine as one tool)", [] {
    return std::make_unique<AsabeModel>("asabe",
                                        find_asabe_implement(asabe_table(), "subsoiler_narrow_point"));
  }, asabe_inputs());
  r.add("asabe-chisel", "ASABE D497 chisel plow, 5 cm straight point", [] {
    return std::make_unique<AsabeModel>("asabe-chisel",
                                        find_asabe_implement(asabe_table(), "chisel_straight_point_5cm"));
  }, asabe_inputs());
  r.add("analytical",
        std::string("the documented default analytical model (") + kDefaultAnalyticalModel + ")",
        [] { return analytical_models().make(kDefaultAnalyticalModel); }, limit_equilibrium_inputs());
  r.add_unavailable("dem", "discrete element model of the tine in a soil bin",
                    "the DEM model is not available in this build");
  return r;
}

std::unique_ptr<DraftModel> make_model(const std::string& name) { return analytical_models().make(name); }

}  // namespace draftlab::models

#include "draftlab/models/registry.hpp"

#include <stdexcept>

#include "draftlab/core/error.hpp"
#include "draftlab/models/asabe_d497.hpp"
#include "draftlab/models/godwin_odogherty.hpp"
#include "draftlab/models/mckyes_ali.hpp"

namespace draftlab::models {

void ModelRegistry::add(const std::string& name, const std::string& summary, Factory factory) {
  for (auto& e : entries_)
    if (e.name == name) {
      e = {name, summary, std::move(factory), ""};
      return;
    }
  entries_.push_back({name, summary, std::move(factory), ""});
}

void ModelRegistry::add_unavailable(const std::string& name, const std::string& summary,
                                    const std::string& reason) {
  for (auto& e : entries_)
    if (e.name == name) {
      e = {name, summary, nullptr, reason};
      return;
    }
  entries_.push_back({name, summary, nullptr, reason});
}

std::string ModelRegistry::names() const {
  std::string out;
  for (const auto& e : entries_) out += (out.empty() ? "" : "|") + e.name;
  return out;
}

std::unique_ptr<DraftModel> ModelRegistry::make(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name != name) continue;
    if (!e.factory) throw std::runtime_error(e.unavailable);
    return e.factory();
  }
  throw InputError({"", std::nullopt, "--model"}, "unknown model '" + name + "'; known: " + names());
}

ModelRegistry analytical_models() {
  ModelRegistry r;
  r.add("mckyes", "McKyes-Ali 3D wedge + side crescents, failure angle minimising N_gamma (McKyes 1985)",
        [] { return std::make_unique<McKyesAliModel>(FailureSearch::kMinimiseWeightFactor); });
  r.add("mckyes-perumpral",
        "McKyes-Ali factors, failure angle minimising the total force (Perumpral et al. 1983)",
        [] { return std::make_unique<McKyesAliModel>(FailureSearch::kMinimiseTotalForce); });
  r.add("godwin", "Godwin-O'Dogherty 2007: crescent above the critical depth, lateral below, v^2 inertia",
        [] { return std::make_unique<GodwinOdoghertyModel>(); });
  // The table is parsed when the model is made, not per prediction.
  r.add("asabe", "ASABE D497 subsoiler, narrow point (the thesis's ripper tine as one tool)", [] {
    return std::make_unique<AsabeModel>("asabe",
                                        find_asabe_implement(asabe_table(), "subsoiler_narrow_point"));
  });
  r.add("asabe-chisel", "ASABE D497 chisel plow, 5 cm straight point", [] {
    return std::make_unique<AsabeModel>("asabe-chisel",
                                        find_asabe_implement(asabe_table(), "chisel_straight_point_5cm"));
  });
  r.add("analytical",
        std::string("the documented default analytical model (") + kDefaultAnalyticalModel + ")",
        [] { return analytical_models().make(kDefaultAnalyticalModel); });
  r.add_unavailable("dem", "discrete element model of the tine in a soil bin",
                    "the DEM model is not available in this build");
  return r;
}

std::unique_ptr<DraftModel> make_model(const std::string& name) { return analytical_models().make(name); }

}  // namespace draftlab::models

#pragma once
// Models by name, for the command line and the closed loop. A registry maps a name to a
// factory and to what the model reads; a name can also be known but unavailable (the DEM until
// the command line, which links the DEM scenario, registers it: app/model_catalogue.hpp), which
// is an error, never a number.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"

namespace draftlab::models {

// The analytical model `analytical` stands for (docs/reference/analysis.md: the documented default).
inline constexpr const char* kDefaultAnalyticalModel = "mckyes";

// What a model's prediction depends on, so that a caller (the closed loop's calibration, an
// effect, `--soil`) never pretends to change what the model ignores.
struct ModelInputs {
  // The Soil fields the prediction moves with (Soil's member names, without units), e.g.
  // cohesion, friction_angle, adhesion; empty: the model ignores the Soil altogether.
  std::vector<std::string> soil;
  bool working_depth = true;  // it runs at the treatment's attained depth when one is given
  // What else it reads (the DEM: the contact parameters of its calibration file).
  std::string other;
  // Each distinct treatment is a simulation (seconds to hours), not a formula (microseconds):
  // callers predict each treatment once, up front, with the cost said first.
  bool simulation = false;

  bool reads_soil(const std::string& field) const;
};

// The analytical models' inputs: every Soil field their equations carry.
ModelInputs limit_equilibrium_inputs();  // McKyes-Ali, Godwin-O'Dogherty
ModelInputs asabe_inputs();              // texture class only

class ModelRegistry {
 public:
  using Factory = std::function<std::unique_ptr<DraftModel>()>;
  struct Entry {
    std::string name;
    std::string summary;
    Factory factory;          // empty when unavailable
    std::string unavailable;  // why, when unavailable
    ModelInputs inputs;
  };

  // Adding a name again replaces it (so "dem" can be registered over its placeholder).
  void add(const std::string& name, const std::string& summary, Factory factory, ModelInputs inputs);
  void add_unavailable(const std::string& name, const std::string& summary, const std::string& reason);
  // InputError (field "--model") for an unknown name.
  const Entry& entry(const std::string& name) const;
  // InputError (field "--model") for an unknown name; std::runtime_error for an unavailable one.
  std::unique_ptr<DraftModel> make(const std::string& name) const;
  const std::vector<Entry>& entries() const { return entries_; }
  std::string names() const;  // "a|b|c"

 private:
  std::vector<Entry> entries_;
};

// mckyes, mckyes-perumpral, godwin, asabe, asabe-chisel, analytical, and the placeholder dem.
ModelRegistry analytical_models();
// analytical_models().make(name).
std::unique_ptr<DraftModel> make_model(const std::string& name);

}  // namespace draftlab::models

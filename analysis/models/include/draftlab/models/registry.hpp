#pragma once
// Models by name, for the command line and the closed loop. A registry maps a name to a
// factory; a name can also be known but unavailable in this build (the DEM until the DEM
// scenario registers it), which is an error, never a number.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "draftlab/core/draft_model.hpp"

namespace draftlab::models {

// The analytical model `analytical` stands for (README: the documented default).
inline constexpr const char* kDefaultAnalyticalModel = "mckyes";

class ModelRegistry {
 public:
  using Factory = std::function<std::unique_ptr<DraftModel>()>;
  struct Entry {
    std::string name;
    std::string summary;
    Factory factory;          // empty when unavailable
    std::string unavailable;  // why, when unavailable
  };

  // Adding a name again replaces it (so "dem" can be registered over its placeholder).
  void add(const std::string& name, const std::string& summary, Factory factory);
  void add_unavailable(const std::string& name, const std::string& summary, const std::string& reason);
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

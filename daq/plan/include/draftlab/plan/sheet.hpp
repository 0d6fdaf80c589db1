#pragma once
// Reading a run sheet back: the CSV `draftlab plan` writes (plan.hpp's to_csv), or any CSV
// with the treatment columns and an optional kind and run_order. A rolling row leaves its
// treatment empty. Errors name the file, line and column.
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/treatment.hpp"

namespace draftlab::plan {

struct PlannedRun {
  std::string kind = "run";            // "run" or "rolling"
  std::optional<Treatment> treatment;  // none on a rolling row
  double width_cm = 5.0;
  std::optional<std::string> run_order;  // as written on the sheet, when it has the column
};

// Throws InputError (file, line, column) for a bad row and for a sheet without runs.
std::vector<PlannedRun> read_sheet(const std::string& path);

// What the operator sees for a planned run: the treatment, or the rolling pass.
std::string label(const PlannedRun& run);

}  // namespace draftlab::plan

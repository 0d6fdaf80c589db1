#include "draftlab/plan/sheet.hpp"

#include "draftlab/core/csv.hpp"
#include "draftlab/core/error.hpp"

namespace draftlab::plan {

std::vector<PlannedRun> read_sheet(const std::string& path) {
  const csv::Table table = csv::read_file(path);
  const auto kind_col = table.column("kind");
  const auto order_col = table.column("run_order");
  const auto columns = csv::treatment_columns(table);
  std::vector<PlannedRun> sheet;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    PlannedRun run;
    run.kind = kind_col ? table.cell(r, *kind_col) : "run";
    if (run.kind != "run" && run.kind != "rolling")
      throw InputError(table.where(r, *kind_col), "'" + run.kind + "' is not run or rolling");
    run.width_cm = columns.width_cm ? table.optional_number(r, *columns.width_cm).value_or(5.0) : 5.0;
    if (order_col) run.run_order = table.cell(r, *order_col);
    if (run.kind == "run") {
      const Treatment t = csv::read_treatment(table, r, columns);
      if (t.speed_kph <= 0.0)
        throw InputError(table.where(r, columns.speed_kph), "a run needs a travel speed above 0 km/h");
      run.treatment = t;
    }
    sheet.push_back(std::move(run));
  }
  if (sheet.empty()) throw InputError({path, std::nullopt, ""}, "the run sheet has no runs");
  return sheet;
}

std::string label(const PlannedRun& run) {
  if (!run.treatment) return "rolling resistance (tine lifted)";
  return describe(*run.treatment);
}

}  // namespace draftlab::plan

#include "draftlab/stats/measured_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "draftlab/core/error.hpp"
#include "draftlab/core/time.hpp"

namespace draftlab::stats {

namespace {

// The design and the response; every other column numeric in every row is carried by name.
constexpr const char* kDesignColumns[] = {"block", "speed_kph", "rake_deg", "depth_cm", "measured_kN_per_cm",
                                          "predicted_kN_per_cm"};
// Carried by name, but the design's or the loop's own: not candidate explanations.
bool standard_column(const std::string& name) {
  for (const char* n : {"width_cm", "replicate", "session", "attained_depth_cm", "run_order"})
    if (name == n) return true;
  return false;
}

// The civil date of a day number since 1970-01-01 (after Hinnant's derivation).
std::string civil_from_days(long z) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  const long y = static_cast<long>(yoe) + era * 400 + (m <= 2);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04ld-%02u-%02u", y, m, d);
  return buf;
}

}  // namespace

bool MeasuredDataset::has_attained_depth() const {
  return !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const MeasuredRun& r) { return r.attained_depth_cm; });
}
bool MeasuredDataset::has_run_order() const {
  return !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const MeasuredRun& r) { return r.run_order; });
}
bool MeasuredDataset::has_start_times() const {
  return !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const MeasuredRun& r) { return r.started_at_s; });
}
bool MeasuredDataset::has_sessions() const {
  return !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const MeasuredRun& r) { return r.session; });
}
bool MeasuredDataset::has_predictions() const {
  return !runs.empty() &&
         std::all_of(runs.begin(), runs.end(), [](const MeasuredRun& r) { return r.predicted_kN_per_cm; });
}

std::vector<int> MeasuredDataset::blocks() const {
  std::set<int> b;
  for (const auto& r : runs) b.insert(r.treatment.block);
  return {b.begin(), b.end()};
}

double MeasuredDataset::covariate(std::size_t run, const std::string& name) const {
  const MeasuredRun& r = runs.at(run);
  if (name == "run_order" && r.run_order) return *r.run_order;
  if (name == "attained_depth_cm" && r.attained_depth_cm) return *r.attained_depth_cm;
  if (name == "depth_shortfall_cm" && r.attained_depth_cm) return r.treatment.depth_cm - *r.attained_depth_cm;
  if (name == "hours_since_first_run" && r.started_at_s) {
    double first = *r.started_at_s;
    for (const auto& o : runs)
      if (o.started_at_s) first = std::min(first, *o.started_at_s);
    return (*r.started_at_s - first) / 3600.0;
  }
  return r.columns.at(name);
}

namespace {

void add_standard_covariates(MeasuredDataset& data) {
  std::vector<std::string> out;
  if (data.has_run_order()) out.push_back("run_order");
  if (data.has_start_times()) out.push_back("hours_since_first_run");
  if (data.has_attained_depth()) {
    out.push_back("attained_depth_cm");
    out.push_back("depth_shortfall_cm");
  }
  for (const auto& c : data.covariates)
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  data.covariates = out;
}

}  // namespace

MeasuredDataset measured_dataset(const csv::Table& table) {
  MeasuredDataset data;
  data.file = table.file;
  std::vector<Treatment> treatments = csv::read_treatments(table);
  const auto measured = table.require_column("measured_kN_per_cm");
  const auto predicted = table.column("predicted_kN_per_cm");
  const auto attained = table.column("attained_depth_cm");
  const auto order = table.column("run_order");
  const auto started = table.column("started_at_utc");
  const auto session = table.column("session");
  if (treatments.empty())
    throw InputError({table.file, std::nullopt, ""}, "no measured runs in the file (a header but no data rows)");

  // Columns that are numbers in every row are carried; others (file names, notes) are not.
  std::vector<std::size_t> design;
  for (const char* name : kDesignColumns)
    if (auto c = table.column(name)) design.push_back(*c);
  std::vector<std::size_t> numeric;
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    if (table.header[c].empty() || std::find(design.begin(), design.end(), c) != design.end()) continue;
    bool all = true;
    for (std::size_t r = 0; r < table.rows.size() && all; ++r) all = csv::parse_finite(table.cell(r, c)).has_value();
    if (all) numeric.push_back(c);
  }

  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    MeasuredRun run;
    run.treatment = treatments[r];
    run.attained_depth_cm = run.treatment.attained_depth_cm;
    run.treatment.attained_depth_cm.reset();
    run.line = table.row_lines[r];
    // A net draft (gross less rolling resistance) near zero may read negative: kept, as measured.
    run.measured_kN_per_cm = table.number(r, measured);
    if (predicted) run.predicted_kN_per_cm = table.optional_number(r, *predicted);
    if (order) run.run_order = table.optional_number(r, *order);
    if (started && !table.cell(r, *started).empty()) {
      run.started_at_s = parse_utc(table.cell(r, *started));
      if (!run.started_at_s)
        throw InputError(table.where(r, *started), utc_refusal(table.cell(r, *started)));
      run.treatment.run_time_s = run.started_at_s;
    }
    if (session && !table.cell(r, *session).empty()) run.session = table.cell(r, *session);
    else if (!session && run.started_at_s)
      run.session = civil_from_days(static_cast<long>(std::floor(*run.started_at_s / 86400.0)));
    if (run.attained_depth_cm && (*run.attained_depth_cm <= 0.0 || *run.attained_depth_cm > 2.0 * run.treatment.depth_cm))
      throw InputError(table.where(r, *attained), "attained depth must be positive and at most twice the nominal depth");
    for (auto c : numeric) run.columns[table.header[c]] = table.number(r, c);
    data.runs.push_back(std::move(run));
  }
  for (auto c : numeric) {
    data.numeric_columns.push_back(table.header[c]);
    if (!standard_column(table.header[c])) data.covariates.push_back(table.header[c]);
  }
  data.session_source = session ? "session column" : "date of started_at_utc";
  add_standard_covariates(data);
  return data;
}

MeasuredDataset parse_measured(const std::string& text, const std::string& file_name) {
  return measured_dataset(csv::parse(text, file_name));
}

MeasuredDataset read_measured(const std::string& path) { return measured_dataset(csv::read_file(path)); }

void join_attained_depths(MeasuredDataset& data, const csv::Table& side) {
  const auto rake = side.require_column("rake_deg");
  const auto nominal = side.column("nominal_depth_cm") ? *side.column("nominal_depth_cm")
                                                       : side.require_column("depth_cm");
  const auto attained = side.require_column("attained_depth_cm");
  const auto block = side.column("block");
  const auto speed = side.column("speed_kph");
  for (auto& run : data.runs) {
    std::optional<double> found;
    for (std::size_t r = 0; r < side.rows.size() && !found; ++r) {
      const auto& t = run.treatment;
      if (std::abs(side.number(r, rake) - t.rake_deg) > 1e-9) continue;
      if (std::abs(side.number(r, nominal) - t.depth_cm) > 1e-9) continue;
      if (block && side.integer(r, *block) != t.block) continue;
      if (speed && std::abs(side.number(r, *speed) - t.speed_kph) > 1e-9) continue;
      found = side.number(r, attained);
      if (*found <= 0.0 || *found > 2.0 * t.depth_cm)
        throw InputError(side.where(r, attained), "attained depth must be positive and at most twice the nominal");
    }
    if (!found)
      throw InputError({data.file, run.line, "attained_depth_cm"},
                       "no attained depth in " + side.file + " for " + describe(run.treatment));
    run.attained_depth_cm = found;
  }
  add_standard_covariates(data);
}

void join_predictions(MeasuredDataset& data, const PredictionTable& predicted) {
  for (auto& run : data.runs) {
    const auto* p = predicted.find(run.treatment);
    if (!p)
      throw InputError({data.file, run.line, "predicted_kN_per_cm"},
                       "no prediction in " + predicted.file() + " for " + describe(run.treatment));
    run.predicted_kN_per_cm = p->predicted_kN_per_cm;
  }
}

void join_predictions(MeasuredDataset& data, const csv::Table& predicted) {
  join_predictions(data, prediction_table(predicted));
}

}  // namespace draftlab::stats

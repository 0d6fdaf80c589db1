#include "draftlab/stats/measured.hpp"


namespace draftlab::stats {

namespace {

struct FactorColumn {
  const char* factor;
  const char* column;
};
constexpr FactorColumn kDesign[] = {
    {"block", "block"}, {"speed", "speed_kph"}, {"rake", "rake_deg"}, {"depth", "depth_cm"}};

// Runs an analysis and gives an error without a location the file and column it concerns.
template <class F>
auto located(const Dataset& data, const std::string& column, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    if (!e.where().file.empty() || !e.where().field.empty() || e.where().line) throw;
    throw InputError({data.source_file, std::nullopt, column}, e.what());
  }
}

}  // namespace

std::vector<std::string> design_factors() {
  std::vector<std::string> out;
  for (const auto& d : kDesign) out.emplace_back(d.factor);
  return out;
}

Dataset analysis_frame(const MeasuredDataset& measured) {
  Dataset data;
  data.source_file = measured.file;
  std::vector<double> response, predicted, block, speed, rake, depth;
  bool all_predicted = true;
  for (const auto& run : measured.runs) {
    data.source_lines.push_back(run.line);
    response.push_back(run.measured_kN_per_cm);
    all_predicted = all_predicted && run.predicted_kN_per_cm;
    predicted.push_back(run.predicted_kN_per_cm.value_or(0.0));
    block.push_back(run.treatment.block);
    speed.push_back(run.treatment.speed_kph);
    rake.push_back(run.treatment.rake_deg);
    depth.push_back(run.treatment.depth_cm);
  }
  data.add_variable(kMeasuredColumn, std::move(response));
  if (all_predicted && !measured.runs.empty()) data.add_variable(kPredictedColumn, std::move(predicted));
  const std::vector<double>* design[] = {&block, &speed, &rake, &depth};
  for (std::size_t i = 0; i < std::size(kDesign); ++i) {
    if (std::string(kDesign[i].column) != kDesign[i].factor) data.add_variable(kDesign[i].column, *design[i]);
    data.add_factor_from_numbers(kDesign[i].factor, *design[i], kDesign[i].column);
  }
  for (const auto& name : measured.numeric_columns) {
    if (data.has_variable(name) || data.has_factor(name)) continue;
    std::vector<double> v;
    for (const auto& run : measured.runs) v.push_back(run.columns.at(name));
    data.add_variable(name, std::move(v));
  }
  return data;
}

Dataset read_measured_dataset(const csv::Table& table) {
  // The analyses' design needs every run's block and, when the file has them, every prediction;
  // the reader leaves either empty where a file has none.
  std::vector<std::size_t> required;
  for (const auto& d : kDesign) required.push_back(table.require_column(d.column));
  table.require_column(kMeasuredColumn);
  if (const auto predicted = table.column(kPredictedColumn)) required.push_back(*predicted);
  for (std::size_t r = 0; r < table.rows.size(); ++r)
    for (auto c : required) (void)table.number(r, c);
  return analysis_frame(measured_dataset(table));
}

MeasuredAnalysis analyse_measured(const Dataset& data, const std::vector<Term>& terms_in) {
  const std::vector<Term> terms = terms_in.empty() ? main_effects_and_two_way(design_factors()) : terms_in;
  MeasuredAnalysis a;
  a.n = data.rows();
  std::vector<std::string> responses{kMeasuredColumn};
  if (data.has_variable(kPredictedColumn)) responses.emplace_back(kPredictedColumn);
  for (const auto& v : responses) {
    auto rows = located(data, v, [&] { return ks_normal_by(data, v, "block"); });
    a.normality.insert(a.normality.end(), rows.begin(), rows.end());
  }
  for (const auto& v : responses)
    a.anova.emplace_back(v, located(data, v, [&] { return glm_type3(data, v, terms); }));
  if (data.has_variable(kPredictedColumn)) {
    const auto& m = data.variable(kMeasuredColumn);
    const auto& p = data.variable(kPredictedColumn);
    a.paired = located(data, kPredictedColumn, [&] { return paired_t(m, p); });
    a.regression = located(data, kPredictedColumn, [&] { return linear_regression(p, m); });
  } else {
    a.not_available = std::string("the CSV has no ") + kPredictedColumn + " column";
  }
  return a;
}

}  // namespace draftlab::stats

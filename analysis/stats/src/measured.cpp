#include "draftlab/stats/measured.hpp"

#include <charconv>

namespace draftlab::stats {

namespace {

struct FactorColumn {
  const char* factor;
  const char* column;
};
constexpr FactorColumn kDesign[] = {
    {"block", "block"}, {"speed", "speed_kph"}, {"rake", "rake_deg"}, {"depth", "depth_cm"}};

std::vector<double> numbers(const csv::Table& t, std::size_t col) {
  std::vector<double> v;
  v.reserve(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) v.push_back(t.number(r, col));
  return v;
}

std::optional<std::vector<double>> all_numbers(const csv::Table& t, std::size_t col) {
  std::vector<double> v;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& s = t.cell(r, col);
    double x = 0.0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
    v.push_back(x);
  }
  return v;
}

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

Dataset read_measured_dataset(const csv::Table& table) {
  std::vector<std::size_t> factor_cols;
  for (const auto& d : kDesign) factor_cols.push_back(table.require_column(d.column));
  const auto measured = table.require_column(kMeasuredColumn);
  const auto predicted = table.column(kPredictedColumn);
  if (table.rows.empty())
    throw InputError({table.file, std::nullopt, ""}, "the file has a header but no data rows");

  Dataset data;
  data.source_file = table.file;
  data.source_lines = table.row_lines;
  // Every cell is checked row by row, so the first bad one is the one named.
  data.add_variable(kMeasuredColumn, numbers(table, measured));
  if (predicted) data.add_variable(kPredictedColumn, numbers(table, *predicted));
  for (std::size_t i = 0; i < std::size(kDesign); ++i) {
    auto v = numbers(table, factor_cols[i]);
    if (std::string(kDesign[i].column) != kDesign[i].factor) data.add_variable(kDesign[i].column, v);
    data.add_factor_from_numbers(kDesign[i].factor, v, kDesign[i].column);
  }
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    const auto& name = table.header[c];
    if (name.empty() || data.has_variable(name) || data.has_factor(name)) continue;
    if (auto v = all_numbers(table, c)) data.add_variable(name, std::move(*v));
  }
  return data;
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

#include "draftlab/stats/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>

namespace draftlab::stats {

namespace {

std::optional<double> as_number(const std::string& s) {
  double v = 0.0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

// Numeric labels in numeric order (so "10" follows "9"), otherwise string order.
bool label_less(const std::string& a, const std::string& b) {
  auto x = as_number(a), y = as_number(b);
  if (x && y && *x != *y) return *x < *y;
  if (x && !y) return true;
  if (!x && y) return false;
  return a < b;
}

std::string number_label(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

}  // namespace

std::size_t Factor::rows_at(std::size_t level) const {
  return static_cast<std::size_t>(std::count(codes.begin(), codes.end(), level));
}

void Dataset::check_new_column(const std::string& name, std::size_t size) {
  if (has_variable(name) || has_factor(name))
    throw std::invalid_argument("dataset: column '" + name + "' added twice");
  if (has_columns_ && size != rows_)
    throw std::invalid_argument("dataset: column '" + name + "' has " + std::to_string(size) + " rows, not " +
                                std::to_string(rows_));
  rows_ = size;
  has_columns_ = true;
}

Dataset& Dataset::add_variable(std::string name, std::vector<double> values) {
  check_new_column(name, values.size());
  variables_.push_back({std::move(name), std::move(values)});
  return *this;
}

Dataset& Dataset::add_factor(std::string name, const std::vector<std::string>& labels,
                             std::string source_column) {
  check_new_column(name, labels.size());
  Factor f;
  f.name = std::move(name);
  f.source_column = source_column.empty() ? f.name : std::move(source_column);
  f.levels = labels;
  std::sort(f.levels.begin(), f.levels.end(), label_less);
  f.levels.erase(std::unique(f.levels.begin(), f.levels.end()), f.levels.end());
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < f.levels.size(); ++i) index[f.levels[i]] = i;
  f.codes.reserve(labels.size());
  for (const auto& l : labels) f.codes.push_back(index.at(l));
  factors_.push_back(std::move(f));
  return *this;
}

Dataset& Dataset::add_factor_from_numbers(std::string name, const std::vector<double>& values,
                                          std::string source_column) {
  std::vector<std::string> labels;
  labels.reserve(values.size());
  for (double v : values) labels.push_back(number_label(v));
  return add_factor(std::move(name), labels, std::move(source_column));
}

bool Dataset::has_variable(const std::string& name) const {
  return std::any_of(variables_.begin(), variables_.end(), [&](const Variable& v) { return v.name == name; });
}

bool Dataset::has_factor(const std::string& name) const {
  return std::any_of(factors_.begin(), factors_.end(), [&](const Factor& f) { return f.name == name; });
}

const std::vector<double>& Dataset::variable(const std::string& name) const {
  for (const auto& v : variables_)
    if (v.name == name) return v.values;
  throw std::out_of_range("dataset has no variable '" + name + "'");
}

const Factor& Dataset::factor(const std::string& name) const {
  for (const auto& f : factors_)
    if (f.name == name) return f;
  throw std::out_of_range("dataset has no factor '" + name + "'");
}

Dataset Dataset::select_rows(const std::vector<std::size_t>& rows) const {
  Dataset out;
  out.source_file = source_file;
  out.rows_ = rows.size();
  out.has_columns_ = has_columns_;
  for (const auto& v : variables_) {
    Variable c{v.name, {}};
    c.values.reserve(rows.size());
    for (auto r : rows) c.values.push_back(v.values.at(r));
    out.variables_.push_back(std::move(c));
  }
  for (const auto& f : factors_) {
    Factor c{f.name, f.levels, {}, f.source_column};
    c.codes.reserve(rows.size());
    for (auto r : rows) c.codes.push_back(f.codes.at(r));
    out.factors_.push_back(std::move(c));
  }
  if (!source_lines.empty())
    for (auto r : rows) out.source_lines.push_back(source_lines.at(r));
  return out;
}

std::vector<std::size_t> Dataset::rows_with(const std::string& factor_name, std::size_t level) const {
  const Factor& f = factor(factor_name);
  std::vector<std::size_t> out;
  for (std::size_t r = 0; r < f.codes.size(); ++r)
    if (f.codes[r] == level) out.push_back(r);
  return out;
}

}  // namespace draftlab::stats

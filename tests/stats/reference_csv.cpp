#include "reference_csv.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace draftlab::testing {

ReferenceCsv::ReferenceCsv(const std::string& path) : table_(csv::read_file(path)) {}

double ReferenceCsv::at(std::size_t row, const std::string& column) const {
  const std::string& s = table_.cell(row, table_.require_column(column));
  if (s == "NA") return std::numeric_limits<double>::quiet_NaN();
  if (s == "Inf") return std::numeric_limits<double>::infinity();
  return table_.number(row, table_.require_column(column));
}

std::string ReferenceCsv::text(std::size_t row, const std::string& column) const {
  return table_.cell(row, table_.require_column(column));
}

double ReferenceCsv::at(const std::string& key_column, const std::string& key,
                        const std::string& column) const {
  const auto k = table_.require_column(key_column);
  for (std::size_t r = 0; r < table_.rows.size(); ++r)
    if (table_.cell(r, k) == key) return at(r, column);
  throw std::runtime_error(table_.file + ": no row with " + key_column + " = " + key);
}

std::string reference_path(const std::string& relative) {
  return std::string(DRAFTLAB_SOURCE_DIR) + "/tests/stats/reference/" + relative;
}

bool close(double actual, double expected, double tol) {
  if (std::isnan(expected)) return std::isnan(actual);
  return std::abs(actual - expected) <= tol * std::max(1.0, std::abs(expected));
}

bool matches_printed(double computed, double printed, int decimals) {
  return std::abs(computed - printed) <= 0.5 * std::pow(10.0, -decimals) + 1e-9;
}

}  // namespace draftlab::testing

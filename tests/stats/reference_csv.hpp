#pragma once
// Reads the reference CSVs that R wrote (write.csv: quoted strings, NA for missing), so a
// test can look values up by a key column and a value column.
#include <string>

#include "draftlab/core/csv.hpp"

namespace draftlab::testing {

class ReferenceCsv {
 public:
  explicit ReferenceCsv(const std::string& path);
  // The value in column `column` of the row whose `key_column` equals key; NaN for NA.
  // Fails the test (throws) when the row or column is missing.
  double at(const std::string& key_column, const std::string& key, const std::string& column) const;
  double at(std::size_t row, const std::string& column) const;
  std::string text(std::size_t row, const std::string& column) const;
  std::size_t rows() const { return table_.rows.size(); }
  const csv::Table& table() const { return table_; }

 private:
  csv::Table table_;
};

// Path of a file under tests/stats/reference/.
std::string reference_path(const std::string& relative);

// |actual - expected| <= tol * max(1, |expected|): 1e-9 relative for large values, absolute
// near zero.
bool close(double actual, double expected, double tol);

// The thesis prints rounded values: a computed value reproduces a printed one when it lies
// within half a unit of the last printed digit (plus rounding slack of the printer).
bool matches_printed(double computed, double printed, int decimals);

}  // namespace draftlab::testing

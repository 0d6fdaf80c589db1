#pragma once
// The value type every analysis in draftlab::stats reads: named numeric columns
// (variables) and named categorical columns (factors), all of the same length.
#include <cstddef>
#include <string>
#include <vector>

namespace draftlab::stats {

// A categorical column. Levels are kept in model order; codes index into levels.
struct Factor {
  std::string name;                 // as terms name it, e.g. "speed"
  std::vector<std::string> levels;  // e.g. {"3", "5"}
  std::vector<std::size_t> codes;   // one per row
  std::string source_column;        // the CSV column it came from (e.g. "speed_kph"), for messages

  std::size_t rows_at(std::size_t level) const;  // how many rows have this level
};

struct Variable {
  std::string name;
  std::vector<double> values;
};

class Dataset {
 public:
  std::size_t rows() const { return rows_; }

  // Adding a column of another length than the first throws std::invalid_argument;
  // so does a name already used.
  Dataset& add_variable(std::string name, std::vector<double> values);
  // Levels sorted numerically when every label is a number, otherwise as strings.
  Dataset& add_factor(std::string name, const std::vector<std::string>& labels,
                      std::string source_column = "");
  // Numbers become labels printed with %g (3, 5, 30, 2.5): the way SPSS and R show them.
  Dataset& add_factor_from_numbers(std::string name, const std::vector<double>& values,
                                   std::string source_column = "");

  bool has_variable(const std::string& name) const;
  bool has_factor(const std::string& name) const;
  // Both throw std::out_of_range naming the column when it is absent.
  const std::vector<double>& variable(const std::string& name) const;
  const Factor& factor(const std::string& name) const;

  const std::vector<Variable>& variables() const { return variables_; }
  const std::vector<Factor>& factors() const { return factors_; }

  // The given rows, in the given order. Factors keep all their levels (an analysis drops
  // the ones that no longer occur, as R's model.frame does).
  Dataset select_rows(const std::vector<std::size_t>& rows) const;
  // Rows whose factor has the given level.
  std::vector<std::size_t> rows_with(const std::string& factor, std::size_t level) const;

  // Where the data came from, so errors can name the file and line. Optional.
  std::string source_file;
  std::vector<long> source_lines;  // 1-based line of each row in source_file, or empty

 private:
  void check_new_column(const std::string& name, std::size_t size);
  std::size_t rows_ = 0;
  bool has_columns_ = false;
  std::vector<Variable> variables_;
  std::vector<Factor> factors_;
};

}  // namespace draftlab::stats

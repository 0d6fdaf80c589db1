#pragma once
// The SPSS-like tables as values: a title, column headings, rows of already formatted cells
// (SPSS's printed precision and style, e.g. ".997", "-.125"), and notes. The text renderer
// lays them out for a terminal; the HTML report renders the same values.
#include <string>
#include <vector>

#include "draftlab/stats/glm.hpp"
#include "draftlab/stats/normality.hpp"
#include "draftlab/stats/paired_t.hpp"
#include "draftlab/stats/regression.hpp"

namespace draftlab::stats {

struct Table {
  std::string title;
  std::vector<std::string> columns;            // headings; the first heads the row labels
  std::vector<std::vector<std::string>> rows;  // each as long as columns; first cell the label
  std::vector<std::string> notes;              // printed under the table
};

// A number as SPSS prints it: fixed decimals, no leading zero (.997, -.125); "" when absent.
std::string spss_number(double v, int decimals);

// One table per variable in rows (consecutive rows of the same variable), groups as columns.
std::vector<Table> ks_tables(const std::vector<GroupKs>& rows);
Table anova_table(const GlmResult& glm);
Table paired_t_table(const PairedT& t, const std::string& a_name, const std::string& b_name);
// Model summary, ANOVA and coefficients, as SPSS REGRESSION prints them.
std::vector<Table> regression_tables(const LinearRegression& fit, const std::string& y_name,
                                     const std::string& x_name);

// Columns padded to their widest cell, labels left, numbers right.
std::string render_text(const Table& table);

}  // namespace draftlab::stats

#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "draftlab/core/error.hpp"
#include "draftlab/core/treatment.hpp"

namespace draftlab::csv {

// A CSV file read whole: a header and rows, each row remembering its line in the file, so
// every error can name file, line and column. Lines starting with '#' are comments. Fields may
// be double-quoted (RFC 4180). CSV as spreadsheets write it is read too: a UTF-8 byte-order
// mark is dropped; a header with more ';' than ',' (or tabs) sets the separator, and in a ';'
// file a number with a decimal comma ("0,42") reads as 0.42; column names match in any case;
// an empty cell or NA (N/A, #N/A, NaN) is a missing value, never zero.
struct Table {
  std::string file;
  char separator = ',';
  std::vector<std::string> header;  // as read (BOM dropped)
  std::vector<std::vector<std::string>> rows;
  std::vector<long> row_lines;  // 1-based line of each row

  std::optional<std::size_t> column(const std::string& name) const;  // any case
  // Throws InputError naming the file and the column when it is missing, with the header as read.
  std::size_t require_column(const std::string& name) const;
  // The header as read, for messages: "block", "speed_kph", ...
  std::string header_as_read() const;

  const std::string& cell(std::size_t row, std::size_t col) const { return rows[row][col]; }
  // Parse a cell as a finite number inside the range its column's unit allows (see
  // value_range); InputError names file, line and column otherwise.
  double number(std::size_t row, std::size_t col) const;
  std::optional<double> optional_number(std::size_t row, std::size_t col) const;  // missing -> nullopt
  bool missing(std::size_t row, std::size_t col) const { return is_missing(cell(row, col)); }
  static bool is_missing(const std::string& cell);  // "", NA, N/A, #N/A, NaN (any case)
  long integer(std::size_t row, std::size_t col) const;
  InputLocation where(std::size_t row, std::size_t col) const;
};

// The values a column may hold, from the unit its name ends in (names carry units): a specific
// draft beyond +-100 kN/cm, a force beyond +-10 MN or an angle beyond a turn is a typo or a
// broken export, not a measurement. Columns without a known unit: +-1e12, so sums of squares
// stay finite.
struct Range {
  double min, max;
};
Range value_range(const std::string& column);

Table read_file(const std::string& path);
Table parse(const std::string& text, const std::string& file_name);

// The whole of s as a finite number ("1.5", "-2e3"); nullopt for anything else ("nan", "inf",
// "1e999", "3 kN", ""). Every number draftlab reads from a user goes through here.
std::optional<double> parse_finite(std::string_view s);
// The whole of s as a whole number ("12", "-3"); nullopt otherwise ("1.5", "1e3", "").
std::optional<long> parse_integer(std::string_view s);

// Split one CSV record (no newline) into fields.
std::vector<std::string> split_record(const std::string& line, char separator = ',');
// Quote a field if it needs it.
std::string escape(const std::string& field);
// A number as a field: ten significant digits, as the exports write them; an absent one is empty.
std::string number_field(double value);
std::string number_field(const std::optional<double>& value);

// Treatments from any CSV with the treatment columns block,speed_kph,rake_deg,depth_cm
// (block optional; width_cm, attained_depth_cm, replicate optional; other columns ignored).
// Each is validated; errors name the file, line and column.
std::vector<Treatment> read_treatments(const Table& table, double default_width_cm = 5.0);

// The same, one row at a time, for files that mix treatment rows with others (a run sheet's
// rolling rows leave the treatment empty).
struct TreatmentColumns {
  std::optional<std::size_t> block;
  std::size_t speed_kph, rake_deg, depth_cm;
  std::optional<std::size_t> width_cm, attained_depth_cm, replicate;
};
TreatmentColumns treatment_columns(const Table& table);  // throws InputError naming a missing column
Treatment read_treatment(const Table& table, std::size_t row, const TreatmentColumns& columns,
                         double default_width_cm = 5.0);

}  // namespace draftlab::csv

#include "draftlab/core/csv.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace draftlab::csv {

namespace {

std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::optional<double> parse_finite(std::string_view s) {
  double v = 0.0;
  if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);  // from_chars refuses a leading '+'
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long> parse_integer(std::string_view s) {
  long v = 0;
  if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::vector<std::string> split_record(const std::string& line, char separator) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && trim(field).empty()) {
      field.clear();  // spaces before an opening quote are not part of the field
      quoted = true;
      was_quoted = true;
    } else if (was_quoted && (c == ' ' || c == '\t') && c != separator) {
      // spaces after the closing quote are not part of the field either
    } else if (c == separator) {
      out.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  out.push_back(was_quoted ? field : trim(field));
  return out;
}

std::string escape(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string number_field(double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", value);
  return buf;
}

std::string number_field(const std::optional<double>& value) { return value ? number_field(*value) : ""; }

namespace {

// The separator a header line uses: the most frequent of ',', ';' and tab outside quotes.
char sniff_separator(const std::string& line) {
  std::size_t comma = 0, semicolon = 0, tab = 0;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    comma += c == ',';
    semicolon += c == ';';
    tab += c == '\t';
  }
  if (semicolon > comma && semicolon >= tab) return ';';
  if (tab > comma && tab > semicolon) return '\t';
  return ',';
}

// "-0,42" or "1,5e3" (one comma between digits, nothing else but a sign and an exponent) as
// "-0.42": the decimal comma of a ';' file. Anything else is left as written.
void decimal_point(std::string& cell) {
  const auto comma = cell.find(',');
  if (comma == std::string::npos || cell.find(',', comma + 1) != std::string::npos) return;
  std::string dotted = cell;
  dotted[comma] = '.';
  if (comma > 0 && std::isdigit(static_cast<unsigned char>(cell[comma - 1])) && comma + 1 < cell.size() &&
      std::isdigit(static_cast<unsigned char>(cell[comma + 1])) && parse_finite(dotted))
    cell = dotted;
}

bool same_name(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

}  // namespace

bool Table::is_missing(const std::string& cell) {
  return cell.empty() || same_name(cell, "NA") || same_name(cell, "N/A") || same_name(cell, "#N/A") ||
         same_name(cell, "NaN");
}

std::string Table::header_as_read() const {
  std::string out;
  for (const auto& h : header) out += (out.empty() ? "\"" : ", \"") + h + "\"";
  return out;
}

Table parse(const std::string& text_in, const std::string& file_name) {
  Table t;
  t.file = file_name;
  // A spreadsheet's UTF-8 byte-order mark would otherwise become part of the first column's name.
  const std::string_view bom = "\xEF\xBB\xBF";
  const std::string text = text_in.compare(0, bom.size(), bom) == 0 ? text_in.substr(bom.size()) : text_in;
  std::istringstream in(text);
  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty() || line[0] == '#') continue;
    if (t.header.empty()) {
      t.separator = sniff_separator(line);
      t.header = split_record(line, t.separator);
      continue;
    }
    auto fields = split_record(line, t.separator);
    if (t.separator == ';')
      for (auto& f : fields) decimal_point(f);
    if (fields.size() != t.header.size())
      throw InputError({file_name, line_no, ""}, "expected " + std::to_string(t.header.size()) +
                                                     " fields as in the header, found " +
                                                     std::to_string(fields.size()));
    t.rows.push_back(std::move(fields));
    t.row_lines.push_back(line_no);
  }
  if (t.header.empty()) throw InputError({file_name, std::nullopt, ""}, "no header line: the file is empty");
  return t;
}

Table read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, std::nullopt, ""}, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

std::optional<std::size_t> Table::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (same_name(header[i], name)) return i;
  return std::nullopt;
}

std::size_t Table::require_column(const std::string& name) const {
  if (auto c = column(name)) return *c;
  throw InputError({file, std::nullopt, name},
                   "required column is missing; the header as read: " + header_as_read() +
                       (separator == ',' ? "" : std::string(" (separator '") + (separator == ';' ? ";" : "tab") + "')"));
}

InputLocation Table::where(std::size_t row, std::size_t col) const {
  return {file, row_lines.at(row), header.at(col)};
}

Range value_range(const std::string& column) {
  std::string name;
  for (char c : column) name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_kn_per_cm")) return {-100.0, 100.0};
  if (ends("_kn")) return {-10000.0, 10000.0};
  if (ends("_deg")) return {-360.0, 360.0};
  if (ends("_cm")) return {-10000.0, 10000.0};
  if (ends("_kph")) return {-200.0, 200.0};
  if (ends("_pct")) return {-1000.0, 1000.0};
  if (ends("_kpa")) return {-1e6, 1e6};
  return {-1e12, 1e12};
}

double Table::number(std::size_t row, std::size_t col) const {
  const std::string& s = cell(row, col);
  if (is_missing(s))
    throw InputError(where(row, col), s.empty() ? "the value is missing (empty)" : "the value is missing ('" + s + "')");
  const auto v = parse_finite(s);
  if (!v) throw InputError(where(row, col), "'" + s + "' is not a finite number");
  const Range r = value_range(header.at(col));
  if (*v < r.min || *v > r.max) {
    char range[96];
    std::snprintf(range, sizeof range, "%g to %g", r.min, r.max);
    throw InputError(where(row, col), "'" + s + "' lies outside " + range + ", the range a '" + header.at(col) +
                                          "' value can take");
  }
  return *v;
}

std::optional<double> Table::optional_number(std::size_t row, std::size_t col) const {
  if (missing(row, col)) return std::nullopt;
  return number(row, col);
}

long Table::integer(std::size_t row, std::size_t col) const {
  const std::string& s = cell(row, col);
  if (is_missing(s))
    throw InputError(where(row, col), s.empty() ? "the value is missing (empty)" : "the value is missing ('" + s + "')");
  const auto v = parse_integer(s);
  if (!v) throw InputError(where(row, col), "'" + s + "' is not an integer");
  return *v;
}

TreatmentColumns treatment_columns(const Table& table) {
  return {table.column("block"),        table.require_column("speed_kph"), table.require_column("rake_deg"),
          table.require_column("depth_cm"), table.column("width_cm"),       table.column("attained_depth_cm"),
          table.column("replicate")};
}

Treatment read_treatment(const Table& table, std::size_t r, const TreatmentColumns& c, double default_width_cm) {
  Treatment t;
  if (c.block && !table.missing(r, *c.block)) t.block = static_cast<int>(table.integer(r, *c.block));
  t.speed_kph = table.number(r, c.speed_kph);
  t.rake_deg = table.number(r, c.rake_deg);
  t.depth_cm = table.number(r, c.depth_cm);
  t.width_cm = c.width_cm ? table.optional_number(r, *c.width_cm).value_or(default_width_cm) : default_width_cm;
  if (c.attained_depth_cm) t.attained_depth_cm = table.optional_number(r, *c.attained_depth_cm);
  if (c.replicate && !table.missing(r, *c.replicate))
    t.replicate = static_cast<int>(table.integer(r, *c.replicate));
  validate(t, table.file, table.row_lines[r]);
  return t;
}

std::vector<Treatment> read_treatments(const Table& table, double default_width_cm) {
  const TreatmentColumns columns = treatment_columns(table);
  std::vector<Treatment> out;
  out.reserve(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) out.push_back(read_treatment(table, r, columns, default_width_cm));
  return out;
}

}  // namespace draftlab::csv

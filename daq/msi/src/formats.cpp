#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "draftlab/core/units.hpp"
#include "draftlab/msi/format.hpp"

namespace draftlab::msi {

std::string_view to_string(Mode mode) { return mode == Mode::gross ? "gross" : "net"; }

std::optional<Mode> mode_from_string(std::string_view text) {
  if (text == "gross") return Mode::gross;
  if (text == "net") return Mode::net;
  return std::nullopt;
}

std::string_view to_string(Unit unit) {
  switch (unit) {
    case Unit::lb: return "lb";
    case Unit::kg: return "kg";
    case Unit::t: return "t";
    case Unit::kN: return "kN";
    case Unit::N: return "N";
  }
  return "?";
}

std::optional<Unit> unit_from_code(std::string_view code) {
  if (code == "lb") return Unit::lb;
  if (code == "kg") return Unit::kg;
  if (code == "t") return Unit::t;
  if (code == "kN") return Unit::kN;
  if (code == "N") return Unit::N;
  return std::nullopt;
}

double kN_per_unit(Unit unit) {
  switch (unit) {
    case Unit::lb: return units::N_to_kN(units::kNewtonsPerPoundForce);
    case Unit::kg: return units::N_to_kN(units::kStandardGravity_m_per_s2);
    case Unit::t: return units::kStandardGravity_m_per_s2;  // 1000 kg x g_n = 9.80665 kN
    case Unit::kN: return 1.0;
    case Unit::N: return units::N_to_kN(1.0);
  }
  return 0.0;
}

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::first_line: return "first_line";
    case RejectReason::partial: return "partial";
    case RejectReason::too_long: return "too_long";
    case RejectReason::stray_byte: return "stray_byte";
    case RejectReason::two_signs: return "two_signs";
    case RejectReason::unknown_unit: return "unknown_unit";
    case RejectReason::bad_number: return "bad_number";
    case RejectReason::bad_mode: return "bad_mode";
    case RejectReason::bad_layout: return "bad_layout";
    case RejectReason::bad_status: return "bad_status";
  }
  return "?";
}

namespace {

Refusal refuse(RejectReason reason, std::string detail) { return {reason, std::move(detail)}; }

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_sign(char c) { return c == '-' || c == '+'; }

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string(s) + "'".
std::string quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  out.append(s);
  out.push_back('\'');
  return out;
}

// A right-justified number field: leading spaces, an optional '-' (when `allow_minus`),
// digits, optionally a decimal point and more digits, then (when `trailing_spaces`) spaces.
// Returns the value, or a refusal naming the field.
std::variant<double, Refusal> number_field(std::string_view field, const char* name, bool allow_minus,
                                           bool trailing_spaces = false) {
  std::size_t signs = 0;
  for (char c : field) signs += is_sign(c);
  if (signs > 1) return refuse(RejectReason::two_signs, std::string(name) + " " + quoted(field) + " has two signs");
  std::size_t i = 0;
  while (i < field.size() && field[i] == ' ') ++i;
  const std::size_t start = i;
  bool negative = false;
  if (i < field.size() && is_sign(field[i])) {
    if (field[i] != '-' || !allow_minus)
      return refuse(RejectReason::bad_number, std::string(name) + " " + quoted(field) + ": sign not allowed here");
    negative = true;
    ++i;
  }
  const std::size_t digits_from = i;
  while (i < field.size() && is_digit(field[i])) ++i;
  if (i == digits_from)
    return refuse(RejectReason::bad_number, std::string(name) + " " + quoted(field) + " has no digits");
  if (i < field.size() && field[i] == '.') {
    const std::size_t frac_from = ++i;
    while (i < field.size() && is_digit(field[i])) ++i;
    if (i == frac_from)
      return refuse(RejectReason::bad_number, std::string(name) + " " + quoted(field) + ": no digit after the point");
  }
  const std::size_t end = i;
  if (trailing_spaces)
    while (i < field.size() && field[i] == ' ') ++i;
  if (i != field.size())
    return refuse(RejectReason::bad_number, std::string(name) + " " + quoted(field) + " is not a number");
  double value = 0.0;
  const char* first = field.data() + (negative ? start + 1 : start);
  auto [p, ec] = std::from_chars(first, field.data() + end, value);
  if (ec != std::errc() || p != field.data() + end || !std::isfinite(value))
    return refuse(RejectReason::bad_number, std::string(name) + " " + quoted(field) + " is out of range");
  return negative ? -value : value;
}

// Formats a value right-justified in `width` characters with `decimals` digits after the point.
std::string justify(double value, int width, int decimals, bool with_sign) {
  char buf[64];
  const double shown = with_sign ? value : std::fabs(value);
  std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, shown);
  std::string s = buf;
  if (static_cast<int>(s.size()) != width)
    throw std::invalid_argument("value " + s + " does not fit a " + std::to_string(width) + "-character field");
  // "-0.00" prints with a sign but reads back as zero; print it as zero.
  if (s.find_first_of("123456789") == std::string::npos && s.find('-') != std::string::npos) {
    std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, 0.0);
    s = buf;
  }
  return s;
}

// MSI standard print string 1 (MSI-8000 / MSI-7300 manuals, Table 6-1):
// TTTTTTT sp UU sp MMMMM CR LF, 16 characters before CR LF.
class String1 final : public LineFormat {
 public:
  std::string name() const override { return "string1"; }
  Framing framing() const override { return {std::nullopt, '\n', std::nullopt, 40}; }

  ParseResult parse(std::string_view content) const override {
    if (content.empty() || content.back() != '\r')
      return refuse(RejectReason::bad_layout, "line does not end in CR LF");
    content.remove_suffix(1);
    if (content.size() < 16)
      return refuse(RejectReason::partial, std::to_string(content.size()) + " characters, string 1 has 16");
    if (content.size() > 16)
      return refuse(RejectReason::too_long, std::to_string(content.size()) + " characters, string 1 has 16");
    if (content[7] != ' ' || content[10] != ' ')
      return refuse(RejectReason::bad_layout, "no space after the tension or the unit field");
    auto number = number_field(content.substr(0, 7), "tension", true);
    if (auto* r = std::get_if<Refusal>(&number)) return *r;
    auto unit = unit_code(content.substr(8, 2));
    if (!unit) return refuse(RejectReason::unknown_unit, "unit " + quoted(content.substr(8, 2)));
    const auto mode_code = content.substr(11, 5);
    Mode mode;
    if (mode_code == "GROSS")
      mode = Mode::gross;
    else if (mode_code == "NET  ")
      mode = Mode::net;
    else
      return refuse(RejectReason::bad_mode, "mode " + quoted(mode_code));
    return Parsed{std::get<double>(number), *unit, mode};
  }

  std::string print(double displayed, Unit unit, Mode mode, int decimals) const override {
    std::string code(to_string(unit));
    if (code.size() == 1) code += ' ';
    return justify(displayed, 7, decimals, true) + " " + code + " " + (mode == Mode::gross ? "GROSS" : "NET  ") +
           "\r\n";
  }

 private:
  static std::optional<Unit> unit_code(std::string_view code) {
    if (code.size() == 2 && code[1] == ' ') code.remove_suffix(1);
    else if (code.size() == 2 && code[0] == ' ') code.remove_prefix(1);
    return unit_from_code(code);
  }
};

// A custom SCCMP string that prints only the number (the MSI-8000HD in msi-protocol.md 1.6):
// optional spaces, the number, optional spaces, then LF or CR LF. The unit is configured.
class Bare final : public LineFormat {
 public:
  explicit Bare(Unit unit) : unit_(unit) {}
  std::string name() const override { return "bare"; }
  Framing framing() const override { return {std::nullopt, '\n', std::nullopt, 24}; }

  ParseResult parse(std::string_view content) const override {
    if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
    if (content.find_first_not_of(' ') == std::string_view::npos)
      return refuse(RejectReason::partial, "empty line");
    if (content.size() > 20) return refuse(RejectReason::too_long, std::to_string(content.size()) + " characters");
    auto number = number_field(content, "number", true, true);
    if (auto* r = std::get_if<Refusal>(&number)) return *r;
    return Parsed{std::get<double>(number), unit_, Mode::gross};
  }

  std::string print(double displayed, Unit, Mode, int decimals) const override {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, displayed);
    std::string s = buf;
    if (s.find_first_of("123456789") == std::string::npos && s[0] == '-') s.erase(0, 1);
    if (s.size() > 20) throw std::invalid_argument("value " + s + " too long for a bare line");
    return s + "\r\n";
  }

 private:
  Unit unit_;
};

// SMA reply: LF s r n m f xxxxxxxxxx uuu CR (msi-protocol.md 2.2).
class Sma final : public LineFormat {
 public:
  std::string name() const override { return "sma"; }
  Framing framing() const override { return {'\n', '\r', std::nullopt, 40}; }

  ParseResult parse(std::string_view content) const override {
    if (content.size() < 18) return refuse(RejectReason::partial, std::to_string(content.size()) + " characters, SMA has 18");
    if (content.size() > 18) return refuse(RejectReason::too_long, std::to_string(content.size()) + " characters, SMA has 18");
    const char status = content[0];
    if (status == 'O' || status == 'E' || status == 'T')
      return refuse(RejectReason::bad_status, std::string("status '") + status + "'");
    if (status != ' ' && status != 'Z' && status != 'U')
      return refuse(RejectReason::bad_layout, std::string("status '") + status + "'");
    if (content[1] < '1' || content[1] > '9') return refuse(RejectReason::bad_layout, "range is not a digit");
    Mode mode;
    switch (content[2]) {
      case 'G': case 'g': mode = Mode::gross; break;
      case 'N': case 'n': mode = Mode::net; break;
      default: return refuse(RejectReason::bad_mode, std::string("mode '") + content[2] + "'");
    }
    if (content[3] != ' ' && content[3] != 'M') return refuse(RejectReason::bad_layout, "motion flag");
    auto number = number_field(content.substr(5, 10), "weight", true);
    if (auto* r = std::get_if<Refusal>(&number)) return *r;
    auto code = content.substr(15, 3);
    while (!code.empty() && code.back() == ' ') code.remove_suffix(1);
    auto unit = unit_from_code(code);
    if (!unit) return refuse(RejectReason::unknown_unit, "unit " + quoted(content.substr(15, 3)));
    return Parsed{std::get<double>(number), *unit, mode};
  }

  std::string print(double displayed, Unit unit, Mode mode, int decimals) const override {
    std::string code(to_string(unit));
    code.resize(3, ' ');
    return std::string("\n 1") + (mode == Mode::gross ? 'G' : 'N') + "M " + justify(displayed, 10, decimals, true) +
           code + "\r";
  }
};

// Rice Lake RLWS / Condec continuous: STX p wwwwwww u g s CR [LF] (msi-protocol.md 2.1).
// Units: L lb, K kg, T tonne (assumed metric, as the MSI 7300 shows), N newton (Transcell).
class Condec final : public LineFormat {
 public:
  std::string name() const override { return "condec"; }
  Framing framing() const override { return {0x02, '\r', '\n', 40}; }

  ParseResult parse(std::string_view content) const override {
    if (content.size() < 11) return refuse(RejectReason::partial, std::to_string(content.size()) + " characters, Condec has 11");
    if (content.size() > 11) return refuse(RejectReason::too_long, std::to_string(content.size()) + " characters, Condec has 11");
    const char polarity = content[0];
    const auto weight = content.substr(1, 7);
    std::size_t signs = is_sign(polarity);
    for (char c : weight) signs += is_sign(c);
    if (signs > 1) return refuse(RejectReason::two_signs, "polarity and weight both carry a sign");
    if (polarity == '^' || polarity == ']')
      return refuse(RejectReason::bad_status, polarity == '^' ? "overload" : "under range");
    if (polarity != ' ' && polarity != '-')
      return refuse(RejectReason::bad_layout, std::string("polarity '") + polarity + "'");
    auto number = number_field(weight, "weight", false);
    if (auto* r = std::get_if<Refusal>(&number)) return *r;
    std::optional<Unit> unit;
    switch (content[8]) {
      case 'L': unit = Unit::lb; break;
      case 'K': unit = Unit::kg; break;
      case 'T': unit = Unit::t; break;
      case 'N': unit = Unit::N; break;
      default: return refuse(RejectReason::unknown_unit, std::string("unit '") + content[8] + "'");
    }
    Mode mode;
    if (content[9] == 'G') mode = Mode::gross;
    else if (content[9] == 'N') mode = Mode::net;
    else return refuse(RejectReason::bad_mode, std::string("mode '") + content[9] + "'");
    const char status = content[10];
    if (status == 'I' || status == 'O') return refuse(RejectReason::bad_status, std::string("status '") + status + "'");
    if (status != ' ' && status != 'M' && status != 'Z')
      return refuse(RejectReason::bad_layout, std::string("status '") + status + "'");
    const double v = std::get<double>(number);
    return Parsed{polarity == '-' ? -v : v, *unit, mode};
  }

  std::string print(double displayed, Unit unit, Mode mode, int decimals) const override {
    char code = 0;
    switch (unit) {
      case Unit::lb: code = 'L'; break;
      case Unit::kg: code = 'K'; break;
      case Unit::t: code = 'T'; break;
      case Unit::N: code = 'N'; break;
      case Unit::kN: throw std::invalid_argument("Condec has no kN unit code");
    }
    std::string weight = justify(displayed, 7, decimals, false);
    const bool negative = displayed < 0 && weight.find_first_of("123456789") != std::string::npos;
    return std::string("\x02") + (negative ? '-' : ' ') + weight + code + (mode == Mode::gross ? 'G' : 'N') + " \r\n";
  }
};

}  // namespace

namespace {

// Every line format by name, the default first: the one list that make_format, the names and
// the help texts read, so a new format is one class and one row here.
struct NamedFormat {
  const char* name;
  std::unique_ptr<LineFormat> (*make)(const FormatOptions&);
};
const NamedFormat kFormats[] = {
    {"string1", [](const FormatOptions&) -> std::unique_ptr<LineFormat> { return std::make_unique<String1>(); }},
    {"bare", [](const FormatOptions& o) -> std::unique_ptr<LineFormat> { return std::make_unique<Bare>(o.bare_unit); }},
    {"sma", [](const FormatOptions&) -> std::unique_ptr<LineFormat> { return std::make_unique<Sma>(); }},
    {"condec", [](const FormatOptions&) -> std::unique_ptr<LineFormat> { return std::make_unique<Condec>(); }},
};

std::string joined(bool mark_default) {
  std::string s;
  for (const NamedFormat& f : kFormats) {
    if (!s.empty()) s += ", ";
    s += f.name;
    if (mark_default && std::string_view(f.name) == kDefaultFormat) s += " (default)";
  }
  return s;
}

}  // namespace

std::unique_ptr<LineFormat> make_format(std::string_view name, FormatOptions options) {
  for (const NamedFormat& f : kFormats)
    if (name == f.name) return f.make(options);
  throw std::invalid_argument("unknown line format '" + std::string(name) + "' (" + joined(false) + ")");
}

std::vector<std::string> format_names() {
  std::vector<std::string> names;
  for (const NamedFormat& f : kFormats) names.emplace_back(f.name);
  return names;
}

std::string format_names_text() { return joined(true); }

}  // namespace draftlab::msi

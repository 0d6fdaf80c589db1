#include "draftlab/core/time.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace draftlab {

namespace {

// Days from 1970-01-01 to a civil date (proleptic Gregorian), after Hinnant's derivation
// ("chrono-compatible low-level date algorithms").
long long days_from_civil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

// Inverse of days_from_civil (same source).
void civil_from_days(long long z, long long& y, unsigned& m, unsigned& d) {
  z += 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<long long>(yoe) + era * 400 + (m <= 2);
}

bool leap(long long y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

unsigned days_in_month(long long y, unsigned m) {
  static const unsigned days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap(y) ? 29 : days[m - 1];
}

// Reads `count` decimal digits at text[at], advancing `at`; false if any is not a digit.
bool digits(std::string_view text, std::size_t& at, int count, long long& value) {
  if (text.size() < at + static_cast<std::size_t>(count)) return false;
  value = 0;
  for (int i = 0; i < count; ++i, ++at) {
    const char c = text[at];
    if (c < '0' || c > '9') return false;
    value = value * 10 + (c - '0');
  }
  return true;
}

bool expect(std::string_view text, std::size_t& at, char c) {
  if (at >= text.size() || text[at] != c) return false;
  ++at;
  return true;
}

// More fraction digits than a nanosecond's say nothing a draft measurement can use.
constexpr int kMaxFractionDigits = 9;

}  // namespace

std::string format_utc(double epoch_s) {
  const double rounded_ms = std::round(epoch_s * 1000.0);
  const auto whole_s = static_cast<long long>(std::floor(rounded_ms / 1000.0));
  const int ms = static_cast<int>(rounded_ms - static_cast<double>(whole_s) * 1000.0);
  const long long days = (whole_s >= 0 ? whole_s : whole_s - 86399) / 86400;
  const long long in_day = whole_s - days * 86400;
  long long y = 0;
  unsigned m = 0, d = 0;
  civil_from_days(days, y, m, d);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02lld:%02lld:%02lld.%03dZ", y, m, d, in_day / 3600,
                in_day / 60 % 60, in_day % 60, ms);
  return buf;
}

std::optional<double> parse_utc(std::string_view text) {
  std::size_t at = 0;
  long long y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0;
  if (!digits(text, at, 4, y) || !expect(text, at, '-') || !digits(text, at, 2, mo) || !expect(text, at, '-') ||
      !digits(text, at, 2, d))
    return std::nullopt;
  if (at >= text.size() || (text[at] != 'T' && text[at] != ' ')) return std::nullopt;
  ++at;
  if (!digits(text, at, 2, h) || !expect(text, at, ':') || !digits(text, at, 2, mi) || !expect(text, at, ':') ||
      !digits(text, at, 2, s))
    return std::nullopt;
  double fraction = 0.0;
  if (at < text.size() && text[at] == '.') {
    ++at;
    long long units = 0;
    int n = 0;
    while (at < text.size() && text[at] >= '0' && text[at] <= '9') {
      if (++n > kMaxFractionDigits) return std::nullopt;
      units = units * 10 + (text[at++] - '0');
    }
    if (n == 0) return std::nullopt;
    // Both exact in a double, so the quotient is the decimal's nearest double (as strtod gives).
    static constexpr double kTen[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
    fraction = static_cast<double>(units) / kTen[n];
  }
  if (!expect(text, at, 'Z') || at != text.size()) return std::nullopt;
  if (mo < 1 || mo > 12 || d < 1 || d > static_cast<long long>(days_in_month(y, static_cast<unsigned>(mo))) || h > 23 || mi > 59 || s > 60)
    return std::nullopt;
  const long long day = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  return static_cast<double>(day * 86400 + h * 3600 + mi * 60 + s) + fraction;
}

std::string utc_refusal(std::string_view text) {
  constexpr std::size_t kQuoted = 40;
  std::string out = "'";
  if (text.size() <= kQuoted) {
    out.append(text);
    out += "'";
  } else {
    out.append(text.substr(0, kQuoted));
    out += "...' (" + std::to_string(text.size()) + " characters)";
  }
  return out + " is not an ISO 8601 UTC time (YYYY-MM-DDTHH:MM:SS[.fraction]Z, at most 9 fraction digits)";
}

std::string duration_text(double seconds) {
  const long t = std::lround(seconds);
  if (t >= 3600) return std::to_string(t / 3600) + " h " + std::to_string((t % 3600) / 60) + " min";
  if (t >= 60) return std::to_string(t / 60) + " min " + std::to_string(t % 60) + " s";
  return std::to_string(t) + " s";
}

}  // namespace draftlab

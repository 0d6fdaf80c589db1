#include "draftlab/store/time.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <regex>

namespace draftlab::store {

std::string format_utc(double epoch_s) {
  const double rounded_ms = std::round(epoch_s * 1000.0);
  auto whole = static_cast<std::time_t>(std::floor(rounded_ms / 1000.0));
  const int ms = static_cast<int>(rounded_ms - static_cast<double>(whole) * 1000.0);
  std::tm tm{};
  gmtime_r(&whole, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

std::optional<double> parse_utc(const std::string& text) {
  static const std::regex pattern(R"(^(\d{4})-(\d{2})-(\d{2})[T ](\d{2}):(\d{2}):(\d{2})(\.\d+)?Z$)");
  std::smatch m;
  if (!std::regex_match(text, m, pattern)) return std::nullopt;
  std::tm tm{};
  tm.tm_year = std::stoi(m[1]) - 1900;
  tm.tm_mon = std::stoi(m[2]) - 1;
  tm.tm_mday = std::stoi(m[3]);
  tm.tm_hour = std::stoi(m[4]);
  tm.tm_min = std::stoi(m[5]);
  tm.tm_sec = std::stoi(m[6]);
  if (tm.tm_mon > 11 || tm.tm_mday < 1 || tm.tm_mday > 31 || tm.tm_hour > 23 || tm.tm_min > 59 || tm.tm_sec > 60)
    return std::nullopt;
  const int mday = tm.tm_mday;
  const std::time_t t = timegm(&tm);
  if (tm.tm_mday != mday) return std::nullopt;  // e.g. 31 February rolled over
  double s = static_cast<double>(t);
  if (m[7].matched) s += std::stod("0" + m[7].str());
  return s;
}

}  // namespace draftlab::store

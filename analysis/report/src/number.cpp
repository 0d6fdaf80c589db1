#include "draftlab/report/number.hpp"

#include <cmath>
#include <cstdio>

namespace draftlab::report {

namespace {

// printf's conversion of one double, `conversion` being 'f' or 'g', with precision and sign flag.
std::string print(double v, char conversion, int precision, bool plus) {
  if (!std::isfinite(v)) return "n/a";
  const char format_f[] = "%.*f", format_g[] = "%.*g", format_pf[] = "%+.*f", format_pg[] = "%+.*g";
  const char* format = conversion == 'f' ? (plus ? format_pf : format_f) : (plus ? format_pg : format_g);
  char buf[64];
  std::snprintf(buf, sizeof buf, format, precision, v);
  std::string s = buf;
  // A negative value that rounds to zero: its digits are all zeros; show it as zero.
  if (s[0] == '-' && s.find_first_not_of("0.", 1) == std::string::npos) {
    if (plus)
      s[0] = '+';
    else
      s.erase(0, 1);
  }
  return s;
}

}  // namespace

std::string fixed(double v, int decimals) { return print(v, 'f', decimals, false); }
std::string signed_fixed(double v, int decimals) { return print(v, 'f', decimals, true); }
std::string significant(double v, int digits) { return print(v, 'g', digits, false); }
std::string signed_significant(double v, int digits) { return print(v, 'g', digits, true); }

}  // namespace draftlab::report

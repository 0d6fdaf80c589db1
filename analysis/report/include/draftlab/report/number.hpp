#pragma once
// How a number reads on a report page (tables, labels, captions): one formatter, so that every
// page prints alike. A value that is not finite prints as "n/a"; a value that rounds to zero prints
// without a minus sign ("0.000", not "-0.000").
#include <string>

namespace draftlab::report {

// Fixed decimals: fixed(1.23456, 3) = "1.235".
std::string fixed(double v, int decimals);
// The same with the sign always shown: signed_fixed(0.5, 1) = "+0.5", for differences.
std::string signed_fixed(double v, int decimals);
// Significant digits, exponent when needed: significant(6.2391e-05, 3) = "6.24e-05"; 6 digits
// (printf's %g) by default: significant(2.5) = "2.5".
std::string significant(double v, int digits = 6);
// The same with the sign always shown, for changes: signed_significant(-3.51, 3) = "-3.51".
std::string signed_significant(double v, int digits = 3);

}  // namespace draftlab::report

#pragma once
// What the MSI stream yields: readings, and lines that were refused with a reason.
// Pure values: no clock, no I/O. The caller that owns the clock stamps arrival times.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace draftlab::msi {

enum class Mode { gross, net };
enum class Unit { lb, kg, t, kN, N };

std::string_view to_string(Mode mode);
std::optional<Mode> mode_from_string(std::string_view text);  // "gross" / "net"
std::string_view to_string(Unit unit);
// Force in kN of one displayed unit: lb and kg are pound-force and kilogram-force, t is the
// metric tonne-force (the MSI 7300 shows metric tonnes).
double kN_per_unit(Unit unit);

// A line the format accepted.
struct Reading {
  double kN = 0.0;
  Mode mode = Mode::gross;
  double displayed = 0.0;  // the number as the display printed it, in `unit`
  Unit unit = Unit::kN;
  std::string raw;            // the line as received, framing bytes included
  std::uint64_t line = 0;     // 1-based count of lines (accepted or not) since the parser was made
  std::uint64_t end_offset = 0;  // byte offset, in the whole stream, just past the line's last byte
};

enum class RejectReason {
  first_line,    // the first line after a stream (re)starts may be a fragment: always dropped
  partial,       // cut short: fewer characters than the format's layout, or the stream ended/restarted mid-line
  too_long,      // more characters than the format's layout allows
  stray_byte,    // a byte outside printable ASCII (0xFF at power-up, line noise) or bytes between frames
  two_signs,     // more than one sign character in the number
  unknown_unit,  // a unit code the format does not define
  bad_number,    // the number field is not a number in the format's syntax
  bad_mode,      // a mode code that is neither gross nor net (tare, total, ...)
  bad_layout,    // separators or terminators not where the format puts them
  bad_status,    // the instrument flagged the value invalid, overloaded or under range
};

std::string_view to_string(RejectReason reason);
inline constexpr int kRejectReasonCount = 10;

struct Rejected {
  RejectReason reason = RejectReason::bad_layout;
  std::string detail;  // human-readable: which field, what was found
  std::string raw;
  std::uint64_t line = 0;
  std::uint64_t end_offset = 0;
};

using Outcome = std::variant<Reading, Rejected>;

}  // namespace draftlab::msi

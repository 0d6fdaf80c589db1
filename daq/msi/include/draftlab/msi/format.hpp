#pragma once
// Line formats: how a rig's display frames and prints a value. Pluggable because rigs are
// configured differently (msi-protocol.md 1.6: one MSI 8000 in the wild sends a bare number).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "draftlab/msi/reading.hpp"

namespace draftlab::msi {

// Where a line starts and ends on the wire.
struct Framing {
  std::optional<std::uint8_t> start;  // STX for Condec, LF for SMA; none for newline-ended lines
  std::uint8_t end = '\n';            // the byte that completes a line
  std::optional<std::uint8_t> trailer;  // a byte that may follow `end` between frames (LF after CR)
  std::size_t max_length = 64;        // bytes of content before the line counts as too long
};

// The content of a line (framing bytes removed) becomes either a reading or a rejection.
struct Parsed {
  double displayed = 0.0;
  Unit unit = Unit::kN;
  Mode mode = Mode::gross;
};
struct Refusal {
  RejectReason reason;
  std::string detail;
};
using ParseResult = std::variant<Parsed, Refusal>;

class LineFormat {
 public:
  virtual ~LineFormat() = default;
  virtual std::string name() const = 0;
  virtual Framing framing() const = 0;
  // `content` is what lies between the framing bytes (for newline formats: before the LF).
  virtual ParseResult parse(std::string_view content) const = 0;
  // The line a display in this format prints for a value (the simulator's and the tests'
  // source of well-formed lines). Throws std::invalid_argument if the value does not fit.
  virtual std::string print(double displayed, Unit unit, Mode mode, int decimals) const = 0;
};

// Options for formats whose lines carry no unit (bare number).
struct FormatOptions {
  Unit bare_unit = Unit::kN;
};

// A format by one of format_names() (string1: MSI standard print string 1, the default; bare;
// sma; condec: Rice Lake RLWS / Condec continuous). Throws std::invalid_argument for an unknown name.
std::unique_ptr<LineFormat> make_format(std::string_view name, FormatOptions options = {});
std::vector<std::string> format_names();
std::string format_names_text();  // "string1 (default), bare, sma, condec", for help texts
inline constexpr const char* kDefaultFormat = "string1";

std::optional<Unit> unit_from_code(std::string_view code);  // "lb", "kg", "t", "kN", "N"

}  // namespace draftlab::msi

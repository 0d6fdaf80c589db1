#include "draftlab/serial/line_settings.hpp"

#include <array>
#include <cmath>

#include "draftlab/core/error.hpp"

namespace draftlab::serial {

namespace {
// The rates Linux termios names (B50 ... B4000000); anything else needs BOTHER, which the
// MSI does not need ("other baud rates are possible by special order only").
constexpr std::array kBauds = {50,     75,     110,    134,    150,    200,     300,     600,     1200,
                               1800,   2400,   4800,   9600,   19200,  38400,   57600,   115200,  230400,
                               460800, 500000, 576000, 921600, 1000000, 1152000, 1500000, 2000000, 2500000,
                               3000000, 3500000, 4000000};
}  // namespace

void apply_frame(LineSettings& settings, std::string_view frame, const std::string& field) {
  auto bad = [&] {
    return InputError({"", std::nullopt, field},
                      "'" + std::string(frame) + "' is not a frame like 8N1 (data bits 5-8, parity N/E/O, stop bits 1-2)");
  };
  if (frame.size() != 3) throw bad();
  const char d = frame[0], p = frame[1], s = frame[2];
  if (d < '5' || d > '8' || (s != '1' && s != '2')) throw bad();
  switch (p) {
    case 'N': case 'n': settings.parity = Parity::none; break;
    case 'E': case 'e': settings.parity = Parity::even; break;
    case 'O': case 'o': settings.parity = Parity::odd; break;
    default: throw bad();
  }
  settings.data_bits = d - '0';
  settings.stop_bits = s - '0';
}

FlowControl parse_flow(std::string_view text, const std::string& field) {
  if (text == "none") return FlowControl::none;
  if (text == "xonxoff") return FlowControl::xon_xoff;
  if (text == "rtscts") return FlowControl::rts_cts;
  throw InputError({"", std::nullopt, field}, "'" + std::string(text) + "' is not one of none, xonxoff, rtscts");
}

int checked_baud(double baud, const std::string& field) {
  for (int b : kBauds)
    if (baud == b) return b;
  throw InputError({"", std::nullopt, field},
                   std::to_string(baud) + " is not a standard baud rate (e.g. 9600, 19200, 38400, 115200)");
}

std::string describe(const LineSettings& s) {
  const char parity = s.parity == Parity::none ? 'N' : s.parity == Parity::even ? 'E' : 'O';
  const char* flow = s.flow == FlowControl::none ? "none" : s.flow == FlowControl::xon_xoff ? "xonxoff" : "rtscts";
  return std::to_string(s.baud) + " " + std::to_string(s.data_bits) + parity + std::to_string(s.stop_bits) +
         ", flow " + flow;
}

}  // namespace draftlab::serial

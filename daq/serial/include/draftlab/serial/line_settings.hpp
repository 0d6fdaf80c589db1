#pragma once
// How the host configures the line. The MSI 8000 sends 9600 baud, 1 stop bit, no parity with
// XON/XOFF on its side (research/msi-protocol.md 1.2); the host opens raw and never writes.
#include <string>
#include <string_view>

namespace draftlab::serial {

enum class Parity { none, odd, even };

// Host-side flow control. xon_xoff honours XOFF/XON bytes from the instrument (IXON) and so
// keeps them out of the data; it never enables IXOFF, which would make the host transmit.
enum class FlowControl { none, xon_xoff, rts_cts };

struct LineSettings {
  int baud = 9600;
  int data_bits = 8;
  Parity parity = Parity::none;
  int stop_bits = 1;
  FlowControl flow = FlowControl::none;
};

// "8N1", "7E1", "8O2": data bits 5-8, parity N/E/O, stop bits 1-2. Throws InputError naming
// `field` (the option the text came from).
void apply_frame(LineSettings& settings, std::string_view frame, const std::string& field = "--frame");
// "none", "xonxoff", "rtscts".
FlowControl parse_flow(std::string_view text, const std::string& field = "--flow");
// A baud rate the kernel's termios supports; throws InputError otherwise.
int checked_baud(double baud, const std::string& field = "--baud");

// "9600 8N1, flow none"
std::string describe(const LineSettings& settings);

}  // namespace draftlab::serial

#pragma once
// Opening a serial device for reading: a USB-serial adapter, an on-board UART or a
// pseudo-terminal. libserialport refuses /dev/pts/* on Linux, so every path is opened and
// configured through termios here, which works for all three; libserialport is used for
// enumeration (ports.hpp).
#include <stdexcept>
#include <string>

#include "draftlab/serial/line_settings.hpp"

namespace draftlab::serial {

// Why a port could not be opened. not_found and busy are the user's to fix at start (exit
// status 2); during a run they only mean "not back yet" and the logger keeps retrying.
class PortError : public std::runtime_error {
 public:
  enum class Kind { not_found, busy, permission, not_a_terminal, unsupported, other };
  PortError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// An open, configured, exclusively locked port. Read-only: the host never transmits
// (an XOFF from the host would pause the instrument).
class OpenPort {
 public:
  OpenPort() = default;
  explicit OpenPort(int fd) : fd_(fd) {}
  OpenPort(OpenPort&& other) noexcept : fd_(other.release()) {}
  OpenPort& operator=(OpenPort&& other) noexcept;
  OpenPort(const OpenPort&) = delete;
  OpenPort& operator=(const OpenPort&) = delete;
  ~OpenPort();

  int fd() const { return fd_; }
  bool is_open() const { return fd_ >= 0; }
  // Hands the descriptor to a new owner (an Asio stream_descriptor).
  int release();

 private:
  int fd_ = -1;
};

// Drops whatever the kernel holds for the port: bytes that arrived before this moment would
// be stamped with a wrong arrival time (the logger calls it again when it starts reading,
// after the store is set up).
void discard_pending_input(int fd);
void discard_pending_input(const OpenPort& port);

// Opens path non-blocking and read-only, without becoming its controlling terminal, takes
// an exclusive lock (flock, plus TIOCEXCL) so a second logger on the same port fails with
// busy instead of stealing half the bytes, sets raw mode and the line settings, and drops
// whatever the kernel buffered before the open (a partial line from before).
OpenPort open_port(const std::string& path, const LineSettings& settings);

}  // namespace draftlab::serial

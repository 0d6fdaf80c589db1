#include "draftlab/serial/port.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <time.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace draftlab::serial {

namespace {

speed_t termios_speed(int baud) {
  switch (baud) {
    case 50: return B50;
    case 75: return B75;
    case 110: return B110;
    case 134: return B134;
    case 150: return B150;
    case 200: return B200;
    case 300: return B300;
    case 600: return B600;
    case 1200: return B1200;
    case 1800: return B1800;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 3500000: return B3500000;
    case 4000000: return B4000000;
    default: throw PortError(PortError::Kind::unsupported, "baud rate " + std::to_string(baud) + " is not supported");
  }
}

tcflag_t size_flag(int data_bits) {
  switch (data_bits) {
    case 5: return CS5;
    case 6: return CS6;
    case 7: return CS7;
    default: return CS8;
  }
}

std::string why(const std::string& path, const char* what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

void configure(int fd, const std::string& path, const LineSettings& s) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) {
    const auto kind = errno == ENOTTY ? PortError::Kind::not_a_terminal : PortError::Kind::other;
    throw PortError(kind, why(path, "not a serial device"));
  }
  cfmakeraw(&t);
  t.c_cflag |= CREAD | CLOCAL;  // CLOCAL: a radio modem without carrier detect still delivers
  t.c_cflag &= ~(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  t.c_cflag |= size_flag(s.data_bits);
  if (s.parity != Parity::none) t.c_cflag |= PARENB | (s.parity == Parity::odd ? PARODD : 0);
  if (s.stop_bits == 2) t.c_cflag |= CSTOPB;
  if (s.flow == FlowControl::rts_cts) t.c_cflag |= CRTSCTS;
  t.c_iflag &= ~(IXON | IXOFF | IXANY);
  if (s.flow == FlowControl::xon_xoff) t.c_iflag |= IXON;  // never IXOFF: the host does not transmit
  if (s.parity != Parity::none) t.c_iflag |= INPCK;         // parity errors read as NUL, then rejected
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  const speed_t speed = termios_speed(s.baud);
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0) throw PortError(PortError::Kind::other, why(path, "cannot configure"));
}

}  // namespace

OpenPort& OpenPort::operator=(OpenPort&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

OpenPort::~OpenPort() {
  if (fd_ >= 0) ::close(fd_);
}

int OpenPort::release() { return std::exchange(fd_, -1); }

void discard_pending_input(int fd) {
  ::tcflush(fd, TCIFLUSH);
  // tcflush drops the line discipline's queue; bytes still in the driver's receive buffer are
  // pushed to it asynchronously, so drain what is readable at once and flush again.
  char scratch[4096];
  struct timespec pause {0, 2'000'000};
  nanosleep(&pause, nullptr);
  while (::read(fd, scratch, sizeof scratch) > 0) {
  }
  ::tcflush(fd, TCIFLUSH);
}

void discard_pending_input(const OpenPort& port) { discard_pending_input(port.fd()); }

OpenPort open_port(const std::string& path, const LineSettings& settings) {
  termios_speed(settings.baud);  // reject an unsupported rate before touching the device
  OpenPort port(::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!port.is_open()) {
    switch (errno) {
      case ENOENT: case ENXIO: case ENODEV:
        throw PortError(PortError::Kind::not_found, why(path, "no such port"));
      case EBUSY: throw PortError(PortError::Kind::busy, why(path, "port is busy"));
      case EACCES: case EPERM:
        throw PortError(PortError::Kind::permission, why(path, "permission denied (is the user in group dialout?)"));
      default: throw PortError(PortError::Kind::other, why(path, "cannot open"));
    }
  }
  if (!isatty(port.fd())) throw PortError(PortError::Kind::not_a_terminal, path + ": not a serial device or terminal");
  // flock works between processes whatever their privileges; TIOCEXCL additionally makes
  // other non-root opens fail with EBUSY.
  if (::flock(port.fd(), LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK)
      throw PortError(PortError::Kind::busy, path + ": port is busy (another program has it open for logging)");
    throw PortError(PortError::Kind::other, why(path, "cannot lock"));
  }
  ::ioctl(port.fd(), TIOCEXCL);
  configure(port.fd(), path, settings);
  discard_pending_input(port);
  return port;
}

}  // namespace draftlab::serial

#pragma once
// A pseudo-terminal pair for the serial tests: the slave stands in for a serial port.
#include <pty.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace draftlab::testing {

struct Pty {
  int master = -1, slave = -1;
  std::string name;
  Pty() {
    char buf[128];
    if (openpty(&master, &slave, buf, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    name = buf;
  }
  // Both ends closed: a reader of the slave sees the device vanish.
  void close() {
    if (master >= 0) ::close(master);
    if (slave >= 0) ::close(slave);
    master = slave = -1;
  }
  ~Pty() { close(); }
};

}  // namespace draftlab::testing

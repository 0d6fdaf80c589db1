// Opening ports: ptys stand in for serial devices (libserialport will not open /dev/pts/*,
// so the transport uses termios, which these tests exercise).
#include "draftlab/serial/port.hpp"

#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "draftlab/core/error.hpp"
#include "draftlab/serial/line_settings.hpp"
#include "draftlab/serial/ports.hpp"
#include "pty_fixture.hpp"

using namespace draftlab::serial;
namespace fs = std::filesystem;

namespace {
using draftlab::testing::Pty;

fs::path temp_dir(const std::string& tag) {
  fs::path d = fs::temp_directory_path() / ("draftlab-serial-" + tag + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(LineSettings, ParsesFrameAndFlow) {
  LineSettings s;
  apply_frame(s, "7E2");
  EXPECT_EQ(s.data_bits, 7);
  EXPECT_EQ(s.parity, Parity::even);
  EXPECT_EQ(s.stop_bits, 2);
  s.flow = parse_flow("xonxoff");
  s.baud = checked_baud(115200);
  EXPECT_EQ(describe(s), "115200 7E2, flow xonxoff");
  EXPECT_EQ(describe(LineSettings{}), "9600 8N1, flow none");  // the MSI default (msi-protocol.md 1.2)
}

TEST(LineSettings, RejectsBadFrameFlowAndBaudNamingTheOption) {
  LineSettings s;
  EXPECT_THROW(apply_frame(s, "9N1"), draftlab::InputError);
  EXPECT_THROW(apply_frame(s, "8X1"), draftlab::InputError);
  EXPECT_THROW(apply_frame(s, "8N3"), draftlab::InputError);
  EXPECT_THROW(parse_flow("hardware"), draftlab::InputError);
  try {
    checked_baud(9601);
    FAIL();
  } catch (const draftlab::InputError& e) {
    EXPECT_EQ(e.where().field, "--baud");
  }
}

TEST(OpenPort, OpensAPtyRawReadOnlyAndReadsWhatTheOtherEndWrites) {
  Pty pty;
  OpenPort port = open_port(pty.name, LineSettings{.baud = 115200});
  termios t{};
  ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO), 0u);  // raw: no line editing, no echo back to the device
  EXPECT_EQ(t.c_iflag & IXOFF, 0u);            // the host never sends XOFF
  EXPECT_EQ(cfgetispeed(&t), static_cast<speed_t>(B115200));
  const std::string line = "   12.5 kN GROSS\r\n";
  ASSERT_EQ(::write(pty.master, line.data(), line.size()), static_cast<ssize_t>(line.size()));
  char buf[64];
  ssize_t n = -1;
  for (int i = 0; i < 100 && n < 0; ++i) {
    n = ::read(port.fd(), buf, sizeof buf);
    if (n < 0) usleep(1000);
  }
  EXPECT_EQ(std::string(buf, n > 0 ? n : 0), line);  // \r kept: raw mode does no translation
  EXPECT_LT(::write(port.fd(), "x", 1), 0);           // opened read-only
}

TEST(OpenPort, ASecondOpenOfTheSamePortIsBusy) {
  Pty pty;
  OpenPort first = open_port(pty.name, LineSettings{});
  try {
    open_port(pty.name, LineSettings{});
    FAIL() << "second open succeeded";
  } catch (const PortError& e) {
    EXPECT_EQ(e.kind(), PortError::Kind::busy);
  }
}

TEST(OpenPort, MissingPathIsNotFoundAndARegularFileIsNotATerminal) {
  try {
    open_port("/dev/ttyDOESNOTEXIST9", LineSettings{});
    FAIL();
  } catch (const PortError& e) {
    EXPECT_EQ(e.kind(), PortError::Kind::not_found);
  }
  const fs::path d = temp_dir("file");
  std::ofstream(d / "plain") << "x";
  try {
    open_port((d / "plain").string(), LineSettings{});
    FAIL();
  } catch (const PortError& e) {
    EXPECT_EQ(e.kind(), PortError::Kind::not_a_terminal);
  }
  fs::remove_all(d);
}

TEST(Ports, ReopenPathPrefersTheByIdLinkOfTheDevice) {
  Pty pty;
  const fs::path d = temp_dir("byid");
  fs::create_symlink(pty.name, d / "usb-FTDI_FT232R_A50285BI-if00-port0");
  EXPECT_EQ(by_id_path_for(pty.name, d.string()), (d / "usb-FTDI_FT232R_A50285BI-if00-port0").string());
  EXPECT_EQ(reopen_path(pty.name, d.string()), (d / "usb-FTDI_FT232R_A50285BI-if00-port0").string());
  // A link given by the user is kept as given.
  fs::create_symlink(pty.name, d / "my-link");
  EXPECT_EQ(reopen_path((d / "my-link").string(), d.string()), (d / "my-link").string());
  // No link: the path itself.
  EXPECT_EQ(reopen_path(pty.name, (d / "none").string()), pty.name);
  fs::remove_all(d);
}

TEST(Ports, FormatsVidPidAsLsusbDoes) { EXPECT_EQ(format_vid_pid(0x0403, 0x6001), "0403:6001"); }

TEST(Ports, EnumerationSucceedsAndEveryPortHasAPath) {
  // libserialport lists from sysfs; a chroot or container without it has nothing to list.
  if (!fs::is_directory("/sys/class/tty")) GTEST_SKIP() << "no /sys/class/tty on this machine";
  for (const auto& p : list_ports()) EXPECT_FALSE(p.path.empty());
}

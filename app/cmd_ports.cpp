#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "command.hpp"
#include "draftlab/serial/ports.hpp"

namespace draftlab::app {

int cmd_ports(const QStringList& args) {
  QCommandLineParser p;
  int status = 0;
  if (!parse_or_exit(p, args,
                     "List the serial ports libserialport finds: path, its stable /dev/serial/by-id name (give\n"
                     "that to 'draftlab log --port' so an adapter that renumbers is found again), USB VID:PID\n"
                     "and description. Pseudo-terminals are not listed; 'draftlab log' opens them by path.",
                     status))
    return status;
  return guarded("ports", [&] {
    // libserialport finds ports under sysfs; a container or chroot often has none mounted.
    // That is not a failure of this machine's ports, only of listing them: say so, exit 0.
    const char* env = std::getenv("DRAFTLAB_SYS_CLASS_TTY");
    const std::string sys_tty = env && *env ? env : "/sys/class/tty";
    std::error_code ec;
    if (!std::filesystem::is_directory(sys_tty, ec) || access(sys_tty.c_str(), R_OK | X_OK) != 0) {
      std::fprintf(stderr,
                   "draftlab ports: cannot list serial ports: %s cannot be read (no sysfs here: a container or "
                   "chroot?). Give the port's path to 'draftlab log --port' instead, e.g. /dev/ttyUSB0.\n",
                   sys_tty.c_str());
      return 0;
    }
    const auto ports = serial::list_ports();
    if (ports.empty()) {
      std::fprintf(stderr, "draftlab ports: no serial ports found\n");
      return 0;
    }
    std::printf("%-16s %-10s %-9s %-40s %s\n", "path", "transport", "usb", "description", "by-id");
    for (const auto& port : ports) {
      const std::string usb =
          port.usb_vid && port.usb_pid ? serial::format_vid_pid(*port.usb_vid, *port.usb_pid) : "-";
      std::string description = port.description;
      if (!port.manufacturer.empty()) description += " (" + port.manufacturer + ")";
      if (!port.serial_number.empty()) description += " s/n " + port.serial_number;
      std::printf("%-16s %-10s %-9s %-40s %s\n", port.path.c_str(), port.transport.c_str(), usb.c_str(),
                  description.c_str(), port.by_id_path.empty() ? "-" : port.by_id_path.c_str());
    }
    return 0;
  });
}

}  // namespace draftlab::app

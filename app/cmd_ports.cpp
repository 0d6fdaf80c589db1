#include <cstdio>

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

#pragma once
// Which serial ports the machine has, and the stable name of each. A USB adapter that drops
// out on a tractor comes back as ttyUSB1 where it was ttyUSB0; /dev/serial/by-id/... names
// the same adapter both times (research/msi-protocol.md 4.1), so the logger reopens by it.
#include <optional>
#include <string>
#include <vector>

namespace draftlab::serial {

struct PortInfo {
  std::string path;        // /dev/ttyUSB0
  std::string by_id_path;  // /dev/serial/by-id/usb-FTDI_..., empty when there is none
  std::string transport;   // native, usb, bluetooth
  std::optional<int> usb_vid;
  std::optional<int> usb_pid;
  std::string description;  // libserialport's description (USB product or driver name)
  std::string manufacturer;
  std::string serial_number;
};

inline constexpr const char* kByIdDir = "/dev/serial/by-id";

// Every port libserialport sees, sorted by path. Throws std::runtime_error when the
// enumeration itself fails.
std::vector<PortInfo> list_ports(const std::string& by_id_dir = kByIdDir);

// The by-id link under by_id_dir that resolves to the same device as path, or empty.
std::string by_id_path_for(const std::string& path, const std::string& by_id_dir = kByIdDir);

// The path to reopen after the device vanishes: the path as given when it is itself a
// link (a by-id name, or a test's symlink to a pty), else its by-id name when it has one,
// else the path as given.
std::string reopen_path(const std::string& path, const std::string& by_id_dir = kByIdDir);

// "0403:6001"
std::string format_vid_pid(int vid, int pid);

}  // namespace draftlab::serial

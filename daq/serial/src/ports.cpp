#include "draftlab/serial/ports.hpp"

#include <libserialport.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <system_error>

namespace draftlab::serial {

namespace fs = std::filesystem;

namespace {

std::string text_or_empty(const char* s) { return s ? s : ""; }

const char* transport_name(sp_transport t) {
  switch (t) {
    case SP_TRANSPORT_USB: return "usb";
    case SP_TRANSPORT_BLUETOOTH: return "bluetooth";
    default: return "native";
  }
}

struct PortListDeleter {
  void operator()(sp_port** list) const { sp_free_port_list(list); }
};

}  // namespace

std::string by_id_path_for(const std::string& path, const std::string& by_id_dir) {
  std::error_code ec;
  const fs::path target = fs::canonical(path, ec);
  if (ec || !fs::is_directory(by_id_dir, ec)) return "";
  std::vector<std::string> matches;
  for (const auto& entry : fs::directory_iterator(by_id_dir, ec)) {
    std::error_code e2;
    if (fs::canonical(entry.path(), e2) == target && !e2) matches.push_back(entry.path().string());
  }
  std::sort(matches.begin(), matches.end());
  return matches.empty() ? "" : matches.front();
}

std::string reopen_path(const std::string& path, const std::string& by_id_dir) {
  std::error_code ec;
  if (fs::is_symlink(path, ec)) return path;
  const std::string by_id = by_id_path_for(path, by_id_dir);
  return by_id.empty() ? path : by_id;
}

std::string format_vid_pid(int vid, int pid) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04x:%04x", vid & 0xffff, pid & 0xffff);
  return buf;
}

std::vector<PortInfo> list_ports(const std::string& by_id_dir) {
  sp_port** raw = nullptr;
  if (sp_list_ports(&raw) != SP_OK) {
    char* msg = sp_last_error_message();
    std::string text = text_or_empty(msg);
    sp_free_error_message(msg);
    throw std::runtime_error("cannot list serial ports: " + text);
  }
  std::unique_ptr<sp_port*, PortListDeleter> list(raw);
  std::vector<PortInfo> ports;
  for (sp_port** p = list.get(); *p; ++p) {
    PortInfo info;
    info.path = text_or_empty(sp_get_port_name(*p));
    info.description = text_or_empty(sp_get_port_description(*p));
    const sp_transport transport = sp_get_port_transport(*p);
    info.transport = transport_name(transport);
    if (transport == SP_TRANSPORT_USB) {
      int vid = 0, pid = 0;
      if (sp_get_port_usb_vid_pid(*p, &vid, &pid) == SP_OK) {
        info.usb_vid = vid;
        info.usb_pid = pid;
      }
      info.manufacturer = text_or_empty(sp_get_port_usb_manufacturer(*p));
      info.serial_number = text_or_empty(sp_get_port_usb_serial(*p));
    }
    info.by_id_path = by_id_path_for(info.path, by_id_dir);
    ports.push_back(std::move(info));
  }
  std::sort(ports.begin(), ports.end(), [](const PortInfo& a, const PortInfo& b) { return a.path < b.path; });
  return ports;
}

}  // namespace draftlab::serial

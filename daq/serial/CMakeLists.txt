# Live serial logging: port enumeration (libserialport), opening ports and ptys through
# termios, the watchdog, and the Boost.Asio logger loop.
draftlab_library(serial
  SOURCES src/line_settings.cpp src/port.cpp src/ports.cpp src/watchdog.cpp src/logger.cpp
  DEPS draftlab::core Boost::headers Threads::Threads
  PRIVATE_DEPS PkgConfig::libserialport)

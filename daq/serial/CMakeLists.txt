# Live serial logging: port enumeration (libserialport), opening ports and ptys through
# termios, the watchdog, and the Boost.Asio logger loop.
draftlab_library(serial
  SOURCES src/line_settings.cpp src/port.cpp src/ports.cpp src/watchdog.cpp src/logger.cpp src/plan_walker.cpp src/line_reader.cpp src/store_ingest.cpp
  DEPS draftlab::core draftlab::msi draftlab::store Boost::headers Threads::Threads
  PRIVATE_DEPS PkgConfig::libserialport)

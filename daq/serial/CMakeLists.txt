# Live serial logging: port enumeration (libserialport), opening ports and ptys through
# termios, the watchdog, and the Boost.Asio logger loop.
draftlab_library(serial
  SOURCES src/line_settings.cpp src/port.cpp src/ports.cpp src/watchdog.cpp src/logger.cpp src/line_reader.cpp src/store_ingest.cpp
          src/field_session.cpp src/stream_health.cpp
  DEPS draftlab::core draftlab::msi draftlab::store draftlab::plan draftlab::runs Boost::headers Threads::Threads
  PRIVATE_DEPS PkgConfig::libserialport)

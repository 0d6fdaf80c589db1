draftlab_library(msi
  SOURCES src/parser.cpp src/formats.cpp src/monitor.cpp
  DEPS draftlab::core)

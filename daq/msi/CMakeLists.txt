draftlab_library(msi
  SOURCES src/parser.cpp src/formats.cpp
  DEPS draftlab::core)

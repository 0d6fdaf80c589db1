draftlab_library(runs
  SOURCES src/robust.cpp src/summary.cpp
  DEPS draftlab::store draftlab::core)

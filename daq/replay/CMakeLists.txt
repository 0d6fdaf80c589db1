draftlab_library(replay
  SOURCES src/ingest.cpp src/manifest.cpp src/replay.cpp
  DEPS draftlab::msi draftlab::store draftlab::core)

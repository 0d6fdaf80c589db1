# Replay runs recorded captures through the live path (daq/serial's RecordedStream): the same
# parser, the same stream-health policy, the same stored events.
draftlab_library(replay
  SOURCES src/manifest.cpp src/replay.cpp
  DEPS draftlab::msi draftlab::serial draftlab::store draftlab::core)

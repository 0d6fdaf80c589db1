draftlab_library(store
  SOURCES src/store.cpp src/schema.cpp src/time.cpp
  DEPS draftlab::core SQLite::SQLite3)

draftlab_library(store
  SOURCES src/store.cpp src/schema.cpp
  DEPS draftlab::core SQLite::SQLite3)

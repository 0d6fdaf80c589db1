draftlab_library(study
  SOURCES src/study.cpp
  DEPS draftlab::core draftlab::stats draftlab::models draftlab::compare draftlab::loop)

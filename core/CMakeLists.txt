draftlab_library(core
  SOURCES src/treatment.cpp src/error.cpp src/csv.cpp
  DEPS Boost::headers)

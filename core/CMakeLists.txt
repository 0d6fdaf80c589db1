draftlab_library(core
  SOURCES src/treatment.cpp src/error.cpp src/csv.cpp src/time.cpp src/file.cpp src/median.cpp src/json.cpp
  DEPS Boost::headers)

draftlab_library(loop
  SOURCES src/baseline.cpp src/effects.cpp src/fit.cpp src/loop.cpp src/structure.cpp src/json.cpp
          src/html.cpp
  DEPS draftlab::core draftlab::stats
  PRIVATE_DEPS Eigen3::Eigen Boost::headers Qt6::Core draftlab::report)

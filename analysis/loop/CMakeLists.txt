draftlab_library(loop
  SOURCES src/dataset.cpp src/baseline.cpp src/effects.cpp src/fit.cpp src/loop.cpp
  DEPS draftlab::core
  PRIVATE_DEPS Eigen3::Eigen Boost::headers)

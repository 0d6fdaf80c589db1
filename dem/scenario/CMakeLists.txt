# DEM scenarios: particle factory, angle of repose and its measurement, calibration, the soil
# bin and the ripper tine, the steady-state window of a force series, the prediction cache.
draftlab_library(scenario
  SOURCES
    src/steady_state.cpp
    src/heap_angle.cpp
    src/tine.cpp
    src/factory.cpp
    src/cache.cpp
    src/optimiser.cpp
    src/calibration.cpp
  DEPS draftlab::core Eigen3::Eigen Boost::headers)

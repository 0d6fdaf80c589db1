# DEM scenarios: particle factory, angle of repose and its measurement, calibration, the soil
# bin and the ripper tine, the steady-state window of a force series, the prediction cache.
set(scenario_sources
  src/steady_state.cpp
  src/heap_angle.cpp
  src/tine.cpp
  src/factory.cpp
  src/cache.cpp
  src/optimiser.cpp
  src/calibration.cpp
  src/fidelity.cpp
  # The simulations, on the DEM engine (dem/engine).
  src/soil.cpp
  src/repose.cpp
  src/soil_bin.cpp
  src/dem_model.cpp)
set(scenario_deps draftlab::core draftlab::dem Eigen3::Eigen Boost::headers)
draftlab_library(scenario SOURCES ${scenario_sources} DEPS ${scenario_deps})

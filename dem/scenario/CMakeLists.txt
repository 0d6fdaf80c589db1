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
  src/fidelity.cpp)
set(scenario_deps draftlab::core Eigen3::Eigen Boost::headers)
# The simulations need the DEM engine (dem/engine); until it is in the tree only the parts
# that do not are built.
if(TARGET draftlab::dem)
  list(APPEND scenario_sources src/soil.cpp src/repose.cpp src/soil_bin.cpp src/dem_model.cpp)
  list(APPEND scenario_deps draftlab::dem)
endif()
draftlab_library(scenario SOURCES ${scenario_sources} DEPS ${scenario_deps})

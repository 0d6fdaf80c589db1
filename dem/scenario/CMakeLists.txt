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
# The simulations need the DEM engine (dem/engine). They are built only on request until the
# engine is on main and their `fast` tests pass (README, DEM scenarios): -DDRAFTLAB_SCENARIO_SIM=ON.
option(DRAFTLAB_SCENARIO_SIM "Build the DEM simulations of dem/scenario (needs dem/engine)" OFF)
if(DRAFTLAB_SCENARIO_SIM AND TARGET draftlab::dem)
  list(APPEND scenario_sources src/soil.cpp src/repose.cpp src/soil_bin.cpp src/dem_model.cpp)
  list(APPEND scenario_deps draftlab::dem)
endif()
draftlab_library(scenario SOURCES ${scenario_sources} DEPS ${scenario_deps})

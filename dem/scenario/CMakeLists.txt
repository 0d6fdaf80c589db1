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
  src/dem_model.cpp
  # The virtual soil lab: the platen bed, the lab tests, the soil calibration on their targets.
  src/platen_bed.cpp
  src/soil_lab.cpp
  src/soil_calibration.cpp
  src/soil_lab_report.cpp)
set(scenario_deps draftlab::core draftlab::dem Eigen3::Eigen Boost::headers)

# model_source_id(): a hash of the engine's and the scenarios' sources, part of every cache key.
file(GLOB_RECURSE model_files CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/dem/engine/src/* ${PROJECT_SOURCE_DIR}/dem/engine/include/*
  ${CMAKE_CURRENT_SOURCE_DIR}/src/* ${CMAKE_CURRENT_SOURCE_DIR}/include/*)
list(TRANSFORM model_files PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE model_paths)
string(REPLACE ";" "|" model_files_arg "${model_files}")
set(model_id_cpp ${CMAKE_CURRENT_BINARY_DIR}/model_source_id.cpp)
add_custom_command(OUTPUT ${model_id_cpp}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} "-DFILES=${model_files_arg}" -DOUT=${model_id_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/model_source_id.cmake
  DEPENDS ${model_paths} ${CMAKE_CURRENT_SOURCE_DIR}/model_source_id.cmake
  COMMENT "Hashing the DEM engine and scenario sources"
  VERBATIM)
draftlab_library(scenario SOURCES ${scenario_sources} ${model_id_cpp} DEPS ${scenario_deps})
